# Tracker benchmark (issue 7): a program, not a test. It renders `sequence` sets with the `ttool`
# executable into a cache, tracks them on one thread and compares with TTool's published figures
# (docs/benchmarks.md, "Tracker").
file(GLOB track_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ttool_track_bench ${track_bench_sources} ${CMAKE_SOURCE_DIR}/tests/bench/common/tracker_setting.cpp)
target_include_directories(ttool_track_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests/bench/common)
target_link_libraries(ttool_track_bench PRIVATE ttool::track ttool::core CLI11::CLI11 nlohmann_json::nlohmann_json
  opencv_imgcodecs TBB::tbb)
target_compile_definitions(ttool_track_bench PRIVATE
  TTOOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" TTOOL_BENCH_CACHE="${CMAKE_BINARY_DIR}/bench-cache/track" TTOOL_EXE="$<TARGET_FILE:ttool>")
# `ttool` is only run to render a set that is not cached yet; tracking a cached or --dataset set
# does not need it, so a tracker-only build can switch the (whole-tree) dependency off.
option(TTOOL_TRACK_BENCH_BUILDS_TTOOL "Build the ttool executable with ttool_track_bench (needed to render sets)" ON)
if(TTOOL_TRACK_BENCH_BUILDS_TTOOL)
  add_dependencies(ttool_track_bench ttool)
endif()
