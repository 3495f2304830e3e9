#pragma once
// Flat tools (circular saw blades, chain bars, saber blades) are thinner than any visual hull of
// them: unless a photo looks along the blade's plane exactly, the silhouettes leave a lens many
// millimetres thick where the blade is 1–2 mm. The thickness is what a user measures with a
// calliper (or reads on the blade), so the mesh stage takes it (--plate-thickness) and presses the
// hull's surface points into a slab of that thickness around the lens's mid-plane: the outline
// stays the silhouettes', the faces become the blade's. Method: docs/carving.md.
#include <Eigen/Core>
#include <cstddef>

#include "ttool/mesh/isolate.hpp"

namespace ttool::mesh {

struct PlateFit {
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();  // a point of the mid-plane (board frame)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();    // the plate's normal (unit)
  double thickness_mm = 0.0;       // the slab the points were pressed into
  double hull_thickness_mm = 0.0;  // the hull's largest extent along the normal, before
  std::size_t points_pressed = 0;  // points moved onto a face
  std::size_t points_dropped = 0;  // off-plane points beyond the outline at the mid-plane
};

// The mid-plane of a thin part's carved region: the normal is the direction of least spread of
// its cells, then the plane is refitted through the middles of the cells' columns along it.
// Throws ttool::Error when the region has fewer than 3 cells.
PlateFit fit_plate_midplane(const OccupancyGrid& region);

// Moves every surface point of `tool` farther than thickness/2 from the mid-plane onto the face
// on its side, with that face's normal, and drops those whose foot on the mid-plane lies outside
// the carved region there (the lens reaches past the blade's rim off the plane). Throws
// ttool::Error for a thickness that is not positive.
PlateFit press_into_plate(IsolatedTool& tool, double thickness_mm);

}  // namespace ttool::mesh
