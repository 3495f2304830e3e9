#pragma once
// Flat tools (circular saw blades, chain bars, saber blades) are thinner than any visual hull of
// them: unless a photo looks along the blade's plane exactly, the silhouettes leave a lens many
// millimetres thick where the blade is 1–2 mm. The thickness is what a user measures with a
// calliper (or reads on the blade), so the mesh stage takes it (--plate-thickness) and presses the
// hull's surface points into a slab of that thickness around the lens's mid-plane: the outline
// stays the silhouettes', the faces become the blade's. Method: docs/carving.md.
#include <Eigen/Core>
#include <cstddef>
#include <optional>

#include "ttool/mesh/isolate.hpp"

namespace ttool::mesh {

struct PlateFit {
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();  // a point of the mid-plane (board frame)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();    // the plate's normal (unit)
  double thickness_mm = 0.0;       // the slab the points were pressed into
  double hull_thickness_mm = 0.0;  // the hull's largest extent along the normal, before
  std::size_t points_pressed = 0;  // points moved onto a face
  std::size_t points_dropped = 0;  // off-plane points beyond the outline at the mid-plane
  double flat_height_mm = 0.0;     // how much of the tool's height is flat, and so pressed
};

// The mid-plane of a thin part's carved region: the normal is the direction of least spread of
// its cells, then the plane is refitted through the middles of the cells' columns along it.
// Throws ttool::Error when the region has fewer than 3 cells.
PlateFit fit_plate_midplane(const OccupancyGrid& region);

// Moves every surface point of `tool` farther than thickness/2 from the mid-plane onto the face
// on its side, with that face's normal, and drops those whose foot on the mid-plane lies outside
// the carved region there (the lens reaches past the blade's rim off the plane). Only the flat
// part is pressed: the heights (along tool.up) where the region's section is a strip, so a spade
// bit's paddle is pressed and its round shank is not; the mid-plane is fitted to that part alone.
// A tool flat over three quarters of its height or more (a blade) is pressed whole.
// Throws ttool::Error for a thickness that is not positive, or when no part of the tool is flat.
PlateFit press_into_plate(IsolatedTool& tool, double thickness_mm);

// A circular saw blade ends at the circle through its tooth tips. Above the stand the carving
// cannot see past the stand's top face, and the roof trim extrudes the blade's section at the
// roof's top down to the cut, which leaves the stand's square corners beside the blade there.
struct DiscClip {
  Eigen::Vector3d centre_mm = Eigen::Vector3d::Zero();  // the tip circle's centre, on the mid-plane
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double tip_radius_mm = 0.0;   // median radius of the tips
  double limit_mm = 0.0;        // points of the roof zone farther from the axis than this were dropped
  std::size_t tips = 0;
  std::size_t points_dropped = 0;
};
// Drops the points of the roof zone (up to IsolatedTool::roof_trim_top_height_mm, where the roof
// trim left the stand's square corners) farther from the blade's axis than the outermost tip the
// circle fit kept or the farthest point above the zone, plus `min_margin_mm`. The circle is fitted
// to the points above the roof zone only. nullopt, and nothing changed, when no tip circle is
// found (fewer than 3 tips).
std::optional<DiscClip> clip_to_tooth_circle(IsolatedTool& tool, double min_margin_mm = 0.25);

}  // namespace ttool::mesh
