find_package(PkgConfig REQUIRED)
pkg_check_modules(APRILTAG REQUIRED IMPORTED_TARGET apriltag)
ttool_add_module(scale
  DEPS ttool::core opencv_aruco opencv_calib3d opencv_imgproc opencv_imgcodecs
  PRIVATE_DEPS PkgConfig::APRILTAG yaml-cpp OpenImageIO::OpenImageIO)
