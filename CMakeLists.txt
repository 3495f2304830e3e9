cmake_minimum_required(VERSION 3.22)
project(ttool VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TTOOL_BUILD_TESTS "Build the GoogleTest suites" ON)
option(TTOOL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

# Every executable, ours and the tests', lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

add_compile_options(-Wall -Wextra)
if(TTOOL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(TtoolDependencies)
include(TtoolModule)

configure_file(cmake/version.hpp.in ${CMAKE_BINARY_DIR}/generated/ttool/version.hpp @ONLY)

add_subdirectory(core)
add_subdirectory(scale)
add_subdirectory(mesh)
add_subdirectory(render)
add_subdirectory(scan)
add_subdirectory(track)
add_subdirectory(tools)

if(TTOOL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install and export (issue 7): an AR application embeds the tracker with
#   find_package(ttool REQUIRED)  +  target_link_libraries(app PRIVATE ttool::track)
# (examples/embed_tracker/, test EmbedPackage.*).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
ttool_install_modules(core render track)
install(TARGETS ttool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT ttoolTargets NAMESPACE ttool:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ttool)
configure_package_config_file(cmake/ttoolConfig.cmake.in ${CMAKE_BINARY_DIR}/generated/ttoolConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ttool)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/ttoolConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/ttoolConfig.cmake ${CMAKE_BINARY_DIR}/generated/ttoolConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ttool)
