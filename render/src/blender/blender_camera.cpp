#include <string>

#include "ttool/core/error.hpp"
#include "ttool/render/blender_export.hpp"

namespace ttool::render {

BlenderCamera blender_camera(const Camera& camera, const Eigen::Isometry3d& world_from_camera) {
  if (camera.model() != CameraModel::Pinhole) {
    throw Error("the Blender export takes pinhole cameras only; render a distorted camera as a wider pinhole view and "
                "remap it through the camera model.");
  }
  if (!world_from_camera.matrix().allFinite()) {
    throw Error("the camera pose given to the Blender export is not finite; pass a rigid transform.");
  }
  BlenderCamera out;
  out.width = camera.width();
  out.height = camera.height();
  // Horizontal sensor fit: the sensor width spans the image width, so fx alone sets the lens.
  out.lens_mm = camera.fx() * out.sensor_width_mm / camera.width();
  // A pixel taller than wide by fx / fy makes fy the vertical focal length in pixels.
  out.pixel_aspect_x = 1.0;
  out.pixel_aspect_y = camera.fx() / camera.fy();
  // Blender puts pixel centres at half-integers and shifts in units of the image width (in
  // horizontal pixels for y): OpenCV's principal point (cx, cy) is Blender's (cx + ½, cy + ½)
  // from the top-left, and a positive shift moves the principal point left and down.
  const double x_from_centre = camera.cx() + 0.5 - 0.5 * camera.width();
  const double y_from_centre = camera.cy() + 0.5 - 0.5 * camera.height();
  out.shift_x = -x_from_centre / camera.width();
  out.shift_y = y_from_centre * (out.pixel_aspect_y / out.pixel_aspect_x) / camera.width();
  // OpenCV camera axes (x right, y down, z forward) → Blender's (x right, y up, looking along −z).
  Eigen::Matrix4d opencv_to_blender = Eigen::Matrix4d::Identity();
  opencv_to_blender(1, 1) = -1.0;
  opencv_to_blender(2, 2) = -1.0;
  out.matrix_world = world_from_camera.matrix() * opencv_to_blender;
  return out;
}

}  // namespace ttool::render
