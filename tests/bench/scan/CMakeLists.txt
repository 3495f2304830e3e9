# Scan benchmarks (docs/benchmarks.md, docs/scan.md): programs, not tests.
set(bench_common ${CMAKE_SOURCE_DIR}/tests/bench/common/bench_machine.cpp)

# The COLMAP driver against ground truth: fountain-P11 camera centres.
add_executable(ttool_scan_bench scan_bench.cpp ${bench_common})
target_include_directories(ttool_scan_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/bench/common)
target_link_libraries(ttool_scan_bench PRIVATE ttool::scan ttool::scale CLI11::CLI11 opencv_imgcodecs opencv_imgproc)
target_compile_definitions(ttool_scan_bench PRIVATE TTOOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" TTOOL_BINARY_DIR="${CMAKE_BINARY_DIR}")

# Synthetic captures of catalogue tools through the whole `ttool scan`.
add_executable(ttool_scan_capture_bench capture_bench.cpp capture_eval.cpp mesh_clip.cpp ${bench_common})
target_include_directories(ttool_scan_capture_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/bench/common)
target_link_libraries(ttool_scan_capture_bench PRIVATE ttool::scan ttool::mesh ttool::scale CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(ttool_scan_capture_bench PRIVATE TTOOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TTOOL_BINARY_DIR="${CMAKE_BINARY_DIR}" TTOOL_EXE="$<TARGET_FILE:ttool>")
add_dependencies(ttool_scan_capture_bench ttool)
