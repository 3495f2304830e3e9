# Classifier benchmark (issue 8): a program, not a test. It renders the train_set.yaml and
# eval_set.yaml sets with the `ttool` executable into a cache, trains with `ttool train`, and
# measures the C++ runtime and the size settling (docs/benchmarks.md, "Classifier"). It runs the
# ttool executable of this build (build target `ttool` first) or the one given with --ttool.
add_executable(ttool_classify_bench classify_bench.cpp ${CMAKE_SOURCE_DIR}/tests/bench/common/bench_machine.cpp
  ${CMAKE_SOURCE_DIR}/tests/bench/common/tracker_setting.cpp)
target_include_directories(ttool_classify_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/bench/common)
target_link_libraries(ttool_classify_bench PRIVATE ttool::track ttool::core CLI11::CLI11 nlohmann_json::nlohmann_json
  opencv_imgcodecs opencv_imgproc yaml-cpp)
target_compile_definitions(ttool_classify_bench PRIVATE
  TTOOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" TTOOL_BENCH_CACHE="${CMAKE_BINARY_DIR}/bench-cache/classify" TTOOL_EXE="$<TARGET_FILE:ttool>")
