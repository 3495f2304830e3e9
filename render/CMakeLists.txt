ttool_add_module(render DEPS ttool::core PRIVATE_DEPS embree TBB::tbb OpenImageIO::OpenImageIO yaml-cpp nlohmann_json::nlohmann_json
  opencv_imgproc opencv_imgcodecs)

# The Cycles script the Blender backend runs (render/blender/ttool_cycles.py), found from the
# build tree by default; TTOOL_CYCLES_SCRIPT overrides it at run time.
target_compile_definitions(ttool_render PRIVATE
  TTOOL_CYCLES_SCRIPT_DEFAULT="${CMAKE_CURRENT_SOURCE_DIR}/blender/ttool_cycles.py")
