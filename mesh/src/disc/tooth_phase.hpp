#pragma once
// Where a saw blade's teeth stand round its axis. The catalogue puts a tooth's cutting corner on
// +x (docs/canonical-frame.md); a scan has no tooth 0, but every tooth is alike, so rolling the
// frame onto the tooth nearest the up direction gives the catalogue's model up to the blade's own
// symmetry. Up projected onto the plane alone leaves the teeth up to half a pitch out of phase,
// where the silhouettes of the scanned and catalogue blades differ most.
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "ttool/core/triangle_mesh.hpp"

namespace ttool::mesh {

struct ToothPhase {
  int teeth = 0;           // tooth count: the outline's strongest angular frequency
  double angle_rad = 0.0;  // the tooth nearest the reference direction, about the axis from `u`
  double spread_rad = 0.0; // circular spread of the tips about the common phase (0: all in step)
  int tips = 0;            // tips that voted
};

// The outline is the farthest point of the mesh's edges in each quarter-degree sector (the edges
// are sampled, so a coarse catalogue mesh has an outline too); the angle is measured in the plane through `centre` normal to `axis`, from `u` towards
// axis × u. `reference` is the angle the chosen tooth should be nearest to. nullopt when the
// outline shows no clear periodic teeth (a plain disc, or too few sectors seen).
std::optional<ToothPhase> tooth_phase(const TriangleMesh& mesh, const Eigen::Vector3d& centre,
                                      const Eigen::Vector3d& axis, const Eigen::Vector3d& u, double reference_rad);

}  // namespace ttool::mesh
