include(GoogleTest)
# One GoogleTest executable per module: tests/<module>/*.cpp -> ttool_<module>_tests.
# TTOOL_SOURCE_DIR lets tests find data/ and ../shared/data (real data, skipped when absent).
foreach(module core mesh scale render scan track tools)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  if(NOT test_sources)
    continue()
  endif()
  set(target ttool_${module}_tests)
  add_executable(${target} ${test_sources} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_data.cpp
    ${CMAKE_CURRENT_SOURCE_DIR}/support/run_command.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${target} PRIVATE
    TTOOL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" TTOOL_BINARY_DIR="${CMAKE_BINARY_DIR}")
  target_link_libraries(${target} PRIVATE ttool::core GTest::gtest GTest::gtest_main opencv_calib3d yaml-cpp)
  if(module STREQUAL "tools")
    # End-to-end tests of the `ttool` executable as a user runs it.
    target_compile_definitions(${target} PRIVATE TTOOL_EXE="$<TARGET_FILE:ttool>")
    add_dependencies(${target} ttool)
  else()
    target_link_libraries(${target} PRIVATE ttool::${module} CGAL::CGAL)
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
endforeach()

# Benchmarks are programs, not tests: each tests/bench/<name>/ with a CMakeLists.txt adds its own.
file(GLOB bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/bench/*)
foreach(dir ${bench_dirs})
  if(EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
