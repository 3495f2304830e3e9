// Where the tool meets the timber it cuts.
#include <algorithm>
#include <cmath>
#include <memory>

#include "recipe_internal.hpp"
#include "ttool/render/shapes.hpp"

namespace ttool::render::recipe_detail {


// The direction the tool advances into work: its axis for bits and bars, the camera's forward
// axis for circular blades.
FeedExtent feed_extent(const RecipeTool& tool, const Eigen::Isometry3d& world_from_model,
                       const Eigen::Isometry3d& world_from_camera) {
  FeedExtent f;
  f.direction = tool.is_disc() ? world_from_camera.linear().col(2) : world_from_model.linear().col(2);
  double lo = 1e300;
  double hi = -1e300;
  for (const auto& v : tool.mesh->vertices) {
    const Eigen::Vector3d p = world_from_model * v;
    const double s = p.dot(f.direction);
    lo = std::min(lo, s);
    if (s > hi) {
      hi = s;
      f.lead_point = p;
    }
  }
  f.length = hi - lo;
  return f;
}

SceneObject beam_at_tip(const FeedExtent& feed, double depth_in, RecipeRandom& rng) {
  const Eigen::Vector3d d = feed.direction;
  Eigen::Vector3d along = d.cross(Eigen::Vector3d::UnitZ());
  along = along.norm() < 1e-6 ? Eigen::Vector3d::UnitX() : along.normalized();
  const Eigen::Vector3d across = along.cross(d);
  const Eigen::Vector3d size(rng.uniform(1200.0, 3000.0), rng.uniform(80.0, 220.0), rng.uniform(80.0, 200.0));
  const Eigen::Vector3d entry = feed.lead_point - d * depth_in;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << along, d, across;
  pose.translation() = entry + d * (0.5 * size.y()) + along * (rng.uniform(-0.3, 0.3) * size.x()) +
                       across * (rng.uniform(-0.35, 0.35) * size.z());
  return timber_beam(size, pose, rng);
}

void bore_beam(SceneObject& beam, const RecipeTool& tool, const Eigen::Isometry3d& world_from_model, double depth_in) {
  if (depth_in < 0.5 || !is_drill_bit(tool)) return;
  Eigen::AlignedBox3d box;
  for (const auto& v : beam.mesh->vertices) box.extend(v);
  const Eigen::Vector3d size = box.sizes();
  // The bit's axis (model z) runs along the beam's y: where it meets the face is the bore's centre.
  const Eigen::Vector3d axis_in_beam = beam.world_from_model.inverse() * world_from_model.translation();
  const Eigen::Vector2d centre(axis_in_beam.x(), axis_in_beam.z());
  double radius = 0.0;
  for (const auto& v : tool.mesh->vertices) {
    if (v.z() >= tool.bounds.max().z() - depth_in) radius = std::max(radius, std::hypot(v.x(), v.y()));
  }
  constexpr double kRimMargin = 2.0;  // mm of face kept outside the rim
  const Eigen::Vector2d room(0.5 * size.x() - radius - kRimMargin, 0.5 * size.z() - radius - kRimMargin);
  if (!(radius > 0.0) || room.minCoeff() <= 0.0) return;
  // A bit entering near the beam's edge would break out of its side: the beam slides across
  // (in its own face plane, so the tip's depth is unchanged) until the whole rim is on the face.
  const Eigen::Vector2d fitted = centre.cwiseMax(-room).cwiseMin(room);
  const Eigen::Vector2d slide = centre - fitted;
  beam.world_from_model = beam.world_from_model * Eigen::Translation3d(slide.x(), 0.0, slide.y());
  const double depth = std::min(depth_in, size.y() - 1.0);
  beam.mesh = std::make_shared<const TriangleMesh>(make_box_with_bore(size, fitted, radius, depth, 64));
}

}  // namespace ttool::render::recipe_detail
