# The runtime tracker (issue 7): sparse viewpoint models and the per-frame contour refiner.
# render is public because the tracker can build silhouettes with the renderer's instance mask
# (measured against the built-in rasteriser, docs/tracker.md) and the tests render sequences.
ttool_add_module(track DEPS ttool::core ttool::render opencv_core opencv_imgproc PRIVATE_DEPS TBB::tbb opencv_imgcodecs opencv_videoio opencv_dnn)
