ttool_add_module(render DEPS ttool::core PRIVATE_DEPS embree TBB::tbb OpenImageIO::OpenImageIO yaml-cpp)

# Measurements and sample pictures for docs/renderer.md; not part of the test suite.
add_executable(ttool_render_bench bench/render_bench.cpp)
target_include_directories(ttool_render_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(ttool_render_bench PRIVATE ttool::render embree TBB::tbb)
