# The COLMAP driver against ground truth: fountain-P11 camera centres (docs/benchmarks.md, docs/scan.md).
add_executable(ttool_scan_bench scan_bench.cpp)
target_link_libraries(ttool_scan_bench PRIVATE ttool::scan ttool::scale CLI11::CLI11 opencv_imgcodecs opencv_imgproc)
target_compile_definitions(ttool_scan_bench PRIVATE TTOOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" TTOOL_BINARY_DIR="${CMAKE_BINARY_DIR}")
