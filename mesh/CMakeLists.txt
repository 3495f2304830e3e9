# CGAL-heavy code lives in few translation units here: one takes ~35 s to compile on 2 cores.
# opencv_core is public: silhouettes and carving views carry cv::Mat masks.
ttool_add_module(mesh DEPS ttool::core opencv_core PRIVATE_DEPS CGAL::CGAL yaml-cpp TBB::tbb opencv_imgproc opencv_imgcodecs opencv_calib3d)
