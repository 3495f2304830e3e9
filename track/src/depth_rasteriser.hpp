#pragma once
// A z-buffer rasteriser for silhouettes and depth of a mesh seen by an ideal pinhole camera.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::track {

struct PinholeView {
  int size = 0;           // square image, size × size pixels
  double focal = 0.0;     // pixels
  double centre = 0.0;    // principal point on both axes
};

// Which faces can be the nearest surface. For a closed, consistently oriented mesh the first
// surface a ray from outside meets is always one it enters through, so the faces turned away
// from the camera never win the depth test and need not be drawn.
enum class FaceCulling {
  none,           // both sides of every face count
  keep_front,     // counter-clockwise seen from outside (normals point out): draw faces facing the camera
  keep_back,      // the same mesh wound the other way (normals point in)
};

// The culling a mesh allows: keep_front/keep_back when every edge is shared by exactly two faces
// that traverse it in opposite directions (closed and consistently oriented), by the sign of its
// volume; none otherwise.
FaceCulling culling_for(const TriangleMesh& mesh);

// The plane of every face, in the mesh's frame: unnormalised normal n = (b − a) × (c − a) and
// offset n · a. Computed once per mesh; a view then culls a face with one dot product.
struct FacePlanes {
  std::vector<Eigen::Vector3d> normals;
  std::vector<double> offsets;
};
FacePlanes face_planes(const TriangleMesh& mesh);

// Which faces a camera at `camera_position` (mesh frame) must draw under `culling`: 1 to draw.
std::vector<std::uint8_t> faces_to_draw(const FacePlanes& planes, FaceCulling culling, const Eigen::Vector3d& camera_position);

// A window [x0, x0 + width) × [y0, y0 + height) of the view's depth image, row-major: the depth
// (mm along z) of the nearest surface through each pixel centre, +inf where the mesh is not hit.
// Outside the window the mesh is not hit either.
struct DepthWindow {
  int x0 = 0, y0 = 0, width = 0, height = 0;
  std::vector<float> depth;
};

// Rasterises only the window that holds the projected mesh (plus a one-pixel border), so a thin
// bit seen side-on costs a strip, not the whole image. Vertices are in the view's camera frame and
// must all lie in front of it (z > 0). `draw`, when given, says which faces to draw (faces_to_draw).
DepthWindow rasterise_depth(const std::vector<Eigen::Vector3d>& vertices_camera,
                            const std::vector<Eigen::Vector3i>& faces, const PinholeView& view,
                            const std::vector<std::uint8_t>* draw = nullptr);

}  // namespace ttool::track
