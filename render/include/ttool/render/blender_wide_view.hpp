#pragma once
// Distorted cameras in Blender: Cycles 3.4 has no radial–tangential or Kannala–Brandt lens, so
// the Blender backend renders a wider pinhole view from the same centre and remaps it through
// ttool::Camera (docs/blender-backend.md has the measured error). A pinhole camera is rendered
// directly.
#include <vector>

#include "ttool/core/camera.hpp"
#include "ttool/render/render.hpp"

namespace ttool::render {

struct WidePinholeView {
  // Same focal lengths as the camera, widened to cover every pixel of its valid field plus a
  // margin for bilinear lookups; for a pinhole camera, the camera itself.
  Camera pinhole = Camera::pinhole(1, 1, 1.0, 1.0, 0.0, 0.0);
  bool is_identity = true;  // the camera is pinhole: no remap
};

// The wider pinhole for `camera`. Throws ttool::Error when the valid field reaches more than
// 75° off axis (a wide fisheye), where a pinhole view would need far too many pixels.
WidePinholeView wide_pinhole_view(const Camera& camera);

// The channels of one frame: linear RGB on view.pinhole, and the labels (instance_mask,
// depth_z, full_masks) already on the camera's own pixel-centre rays (a pinhole camera: Cycles'
// label passes; a distorted one: Blender ray casts along Camera::unproject of each pixel centre,
// which no pinhole grid can match to the ~0.01 px a thin drill bit's IoU needs).
struct WideViewImages {
  std::vector<float> rgb;  // 3 per pixel of view.pinhole
  RenderOutput labels;     // at the camera's size; its rgb is ignored
};

// The frame as `camera` sees it: RGB bilinear from the pinhole view at each pixel centre's ray
// (Camera::unproject, as our renderer's RayTable), the labels as given, depth_ray from depth_z
// and the pixel's ray, valid where the ray exists. Pixels outside the valid field are 0
// everywhere, as ours.
RenderOutput remap_wide_view(const Camera& camera, const WidePinholeView& view, const WideViewImages& images);

}  // namespace ttool::render
