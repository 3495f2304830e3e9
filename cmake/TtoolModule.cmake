# ttool_add_module(NAME DEPS <targets...>)
# One library per top-level module: sources are NAME/src/*.cpp, public headers NAME/include/ttool/NAME/.
# A module with no sources yet is an INTERFACE target, so dependents can already name it.
function(ttool_add_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  set(target ttool_${name})
  if(sources)
    add_library(${target} ${sources})
    target_include_directories(${target} PUBLIC
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
      $<INSTALL_INTERFACE:include>)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE
      $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
      $<INSTALL_INTERFACE:include>)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
  add_library(ttool::${name} ALIAS ${target})
endfunction()

# ttool_install_modules(<module>...)
# Installs the modules' static libraries, their public headers (include/ttool/<module>/) and the
# generated ttool/version.hpp, and exports them as ttool::<module> in ttoolTargets.cmake, so that
# an application does find_package(ttool) and links ttool::track (cmake/ttoolConfig.cmake.in).
function(ttool_install_modules)
  include(GNUInstallDirs)
  foreach(name ${ARGN})
    set(target ttool_${name})
    set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
    install(TARGETS ${target} EXPORT ttoolTargets
      ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
      LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
      INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(DIRECTORY ${CMAKE_SOURCE_DIR}/${name}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endforeach()
  install(FILES ${CMAKE_BINARY_DIR}/generated/ttool/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ttool)
endfunction()
