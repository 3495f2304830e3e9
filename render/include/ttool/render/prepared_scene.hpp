#pragma once
#include <Eigen/Geometry>
#include <memory>

#include "ttool/render/scene.hpp"

namespace ttool::render {

// A Scene made ready to render: the Embree BVH over all objects in world coordinates, run-time
// materials with their textures, the environment's sampling density and the area lights.
// Immutable after construction and safe to render from many threads; reuse it for every image
// of a static scene (e.g. a camera moving through a tracking sequence).
class PreparedScene {
 public:
  // Throws ttool::Error for an object without a mesh, an index out of range, non-finite
  // vertices, brush arrays of the wrong size, or an unreadable texture or environment map.
  explicit PreparedScene(const Scene& scene);
  ~PreparedScene();
  PreparedScene(const PreparedScene&) = delete;
  PreparedScene& operator=(const PreparedScene&) = delete;

  const Eigen::Isometry3d& world_from_camera() const;
  int object_count() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace ttool::render
