ttool_add_module(scan DEPS ttool::core ttool::scale PRIVATE_DEPS opencv_imgcodecs opencv_imgproc opencv_calib3d)
