// Where the tool meets the timber it cuts.
#include <cmath>

#include "recipe_internal.hpp"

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

}  // namespace ttool::render::recipe_detail
