#pragma once
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::mesh {

// The three frame conventions of docs/canonical-frame.md.
enum class ToolShape { bit, disc, bar };

// From the typology that starts a tool id: *_drill_bit and self_feeding_bit -> bit,
// circular_saw_blade -> disc, saber_saw_blade and the chain bars -> bar. Throws ttool::Error naming
// the id when its typology is none of these.
ToolShape tool_shape_of_id(const std::string& tool_id);

struct CanonicalFrameOptions {
  ToolShape shape = ToolShape::bit;
  // In the mesh's input frame: from the stand towards the tool's free end (the tip for bits).
  // Only its sign matters for bits and bars; for a disc it fixes the roll (x is up's projection
  // onto the blade plane).
  Eigen::Vector3d up = {0, 0, -1};
  // Shank length hidden in the stand or chuck (bits, bars; user-supplied, mm): the origin goes
  // this far beyond the lowest visible point along the axis. Ignored for discs.
  double hidden_length_mm = 0.0;
  // Bits with a flat part pressed to a plate (a spade bit's paddle, --plate-thickness): the
  // plate's normal in the input frame. x is then the plate's width direction (normal × z), which
  // the whole paddle fixes, rather than the widest direction of the point, which a short carved
  // tip fixes poorly. Ignored for discs and bars, and when it lies within 30° of the axis.
  std::optional<Eigen::Vector3d> flat_normal;
};

struct CanonicalFrame {
  Eigen::Isometry3d canonical_from_input = Eigen::Isometry3d::Identity();
  // Bits and bars: from the origin to the farthest point along +z (hidden length included).
  // Discs: the plate's extent along the arbor axis (its thickness).
  double length_mm = 0.0;
  // Bits: twice the largest distance from the axis. Discs: twice the largest distance from the
  // arbor centre in the blade plane. Bars: the extent along x (the blade's width).
  double diameter_mm = 0.0;
  // One sentence on what was fixed from the geometry and what is arbitrary.
  std::string convention;
};

// The canonical frame of a closed model from its volume moments (docs/wrap.md): the principal
// axis of inertia is the tool axis (bits, bars) or the arbor axis (discs). Throws ttool::Error
// when the mesh is empty or encloses no volume.
CanonicalFrame canonical_frame(const TriangleMesh& mesh, const CanonicalFrameOptions& options);

// Every vertex moved by T, brush directions turned with it; faces unchanged.
TriangleMesh transformed_mesh(const TriangleMesh& mesh, const Eigen::Isometry3d& T);

}  // namespace ttool::mesh
