# The scan stage: COLMAP driver, scale from the board, and the mesh stage that turns the metric
# cameras into a library model (silhouettes, carving, CGAL wrap) with its HTML report.
ttool_add_module(scan DEPS ttool::core ttool::scale ttool::mesh ttool::render PRIVATE_DEPS opencv_imgcodecs opencv_imgproc opencv_calib3d TBB::tbb)
