#pragma once
// Rendering a ttool Scene with Blender Cycles: the scene export (a job directory with a JSON
// description and OBJ meshes in mm, docs/formats/blender-job.md) and the headless run of
// render/blender/ttool_cycles.py. One Blender process renders every frame of a job, so its
// start-up is paid once. The Blender backend (`ttool render --backend blender`) and the render
// benchmark (tests/bench/render) are built on this.
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/render/render.hpp"
#include "ttool/render/scene.hpp"

namespace ttool::render {

// The labels of a frame, through the ray of each pixel centre: the object index and depth
// (<out_dir>/<name>_labels.*), and for each id of `full_mask_ids` the object index with only that
// object visible (<out_dir>/<name>_full<id>.*), docs/formats/blender-job.md. Either Cycles' own
// passes on the pinhole `camera` (multilayer EXR; exact for a pinhole camera), or, when `rays`
// is set, Blender BVH ray casts along the unit camera-frame rays of that file (width × height
// × 3 float32, little-endian, row-major; (0, 0, 0) for no ray), written as raw float32 files.
struct BlenderLabelPass {
  Camera camera = Camera::pinhole(1, 1, 1.0, 1.0, 0.0, 0.0);  // pinhole; unused with `rays`
  std::vector<std::uint16_t> full_mask_ids;
  std::filesystem::path rays;
  int rays_width = 0;
  int rays_height = 0;
};

// One image: the camera, where it is, and the sampling. Written to <out_dir>/<name>.exr as
// linear RGB float.
struct BlenderFrame {
  std::string name;  // file stem: letters, digits, '_', '-' and '.'
  Camera camera = Camera::pinhole(64, 64, 64.0, 64.0, 31.5, 31.5);  // pinhole: Cycles' own camera
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();  // OpenCV camera axes
  std::uint64_t seed = 0;
  int samples_per_pixel = 64;
  std::optional<BlenderLabelPass> labels;
};

// A static scene and the frames rendered of it. `options` gives the light paths: max_bounces,
// the indirect clamp (exact in Cycles for ClampMeasure::rgb_sum) and the threads; its
// samples_per_pixel is ignored (each frame has its own).
struct BlenderSceneJob {
  Scene scene;
  RenderOptions options;
  std::vector<BlenderFrame> frames;
};

struct BlenderJob {
  std::vector<BlenderSceneJob> scenes;
  int threads = 0;  // Cycles CPU threads; 0: all cores
};

// Blender's camera for an OpenCV pinhole camera at `world_from_camera`: horizontal sensor fit,
// focal length and lens shift for fx and (cx, cy) (OpenCV puts pixel centres at integers,
// Blender at half-integers), pixel aspect for fy ≠ fx, and the camera object's matrix (Blender
// cameras look along −z with +y up: OpenCV axes times diag(1, −1, −1)).
struct BlenderCamera {
  int width = 0;
  int height = 0;
  double sensor_width_mm = 36.0;
  double lens_mm = 0.0;
  double shift_x = 0.0;
  double shift_y = 0.0;
  double pixel_aspect_x = 1.0;
  double pixel_aspect_y = 1.0;
  Eigen::Matrix4d matrix_world = Eigen::Matrix4d::Identity();
};
// Throws ttool::Error for a camera that is not pinhole.
BlenderCamera blender_camera(const Camera& camera, const Eigen::Isometry3d& world_from_camera);

// The Principled BSDF (or Diffuse / Emission shader) inputs a material maps to, as the JSON
// object the script reads ("shader" names the node). Conductor: metallic 1, base colour = the
// normal-incidence reflectance of the complex IOR, same roughness and anisotropic, the tangent
// from the brush attribute turned by Anisotropic Rotation 0.25 (our larger roughness lies across
// the brush, Blender's along the tangent). Diffuse with specular 0: Blender's Lambertian Diffuse
// BSDF (exact); otherwise the Principled BSDF with the same specular and roughness. What cannot
// be carried over exactly (wood grain: its mean colour; paint wear: bare metal left out) is
// listed in "approximations".
nlohmann::json blender_material(const MaterialDesc& material);

// Normal-incidence reflectance ((η−1)² + κ²) / ((η+1)² + κ²) per channel.
Rgb conductor_normal_reflectance(const Conductor& conductor);

// Writes the job: <job_dir>/job.json; each object's mesh as <job_dir>/meshes/s<scene>_o<object>.obj
// (model frame, mm; with the renderer's per-corner normals when shading is smooth) and its
// brush directions as .brush (docs/formats/brush.md); an in-memory or procedural environment as
// <job_dir>/env_s<scene>.exr. Returns the path of job.json. Identical jobs give identical files.
std::filesystem::path write_blender_job(const BlenderJob& job, const std::filesystem::path& job_dir);

// The script Blender runs: $TTOOL_CYCLES_SCRIPT, else the one in the source tree this was built
// from. Throws ttool::Error when it does not exist.
std::filesystem::path cycles_script_path();

// The Blender executable: $TTOOL_BLENDER, else `blender` on PATH. Throws ttool::Error saying
// how to install it when neither exists.
std::filesystem::path find_blender();

struct BlenderFrameResult {
  std::string name;
  std::filesystem::path image;  // <out_dir>/<name>.exr
  double render_seconds = 0.0;  // wall time of bpy.ops.render.render for this frame
  double render_cpu_seconds = 0.0;  // CPU time of the Blender process (all threads) meanwhile
};

struct BlenderRunReport {
  // Empty when every frame finished; else why Blender stopped, naming the frame (the message
  // run_blender throws).
  std::string failure;
  double process_seconds = 0.0;  // launch to exit
  // Launch until the first frame starts rendering: Blender's start-up, the script's imports
  // and building the first scene.
  double startup_seconds = 0.0;
  std::vector<double> scene_build_seconds;  // per scene, inside the script
  std::vector<BlenderFrameResult> frames;   // in job order
  std::filesystem::path log;                // Blender's stdout and stderr
};

// Runs `blender -b --factory-startup --python-exit-code 2 -P <script> -- <job.json> <out_dir>`
// and reads the script's timing log (<out_dir>/cycles_log.json). Frames finished before a crash
// stay on disk; a crash throws ttool::Error naming the frame it stopped at and the log.
BlenderRunReport run_blender(const std::filesystem::path& job_json, const std::filesystem::path& out_dir);
// The same, but a crash is reported in BlenderRunReport::failure instead of thrown, so the
// caller can keep the frames that finished. A Blender that cannot be found or started still throws.
BlenderRunReport run_blender_until_failure(const std::filesystem::path& job_json, const std::filesystem::path& out_dir);

}  // namespace ttool::render
