# Render benchmarks: programs, not tests (docs/benchmarks.md, docs/renderer.md).
# They use the renderer's internal headers (render/src) to reach Embree directly.

# Micro-measurements for docs/renderer.md: packet vs single rays, sub-pixel ray cost, render times.
add_executable(ttool_render_bench render_bench.cpp)
target_include_directories(ttool_render_bench PRIVATE ${CMAKE_SOURCE_DIR}/render/src)
target_link_libraries(ttool_render_bench PRIVATE ttool::render embree TBB::tbb)

# Our renderer against Blender Cycles at equal RMSE, and our ray rate against raw Embree.
file(GLOB cycles_bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cycles/*.cpp)
add_executable(ttool_render_vs_cycles ${cycles_bench_sources})
target_include_directories(ttool_render_vs_cycles PRIVATE ${CMAKE_SOURCE_DIR}/render/src)
target_link_libraries(ttool_render_vs_cycles PRIVATE ttool::render embree TBB::tbb)
target_link_libraries(ttool_render_vs_cycles PRIVATE CLI11::CLI11)
target_compile_definitions(ttool_render_vs_cycles PRIVATE TTOOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
