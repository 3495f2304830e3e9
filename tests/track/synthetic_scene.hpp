#pragma once
// Small synthetic tracking scenes for the tracker tests: a closed spade-bit-like shape, the TTool
// camera (or the same numbers inline when the real calibration is absent), and frames rendered
// with the path tracer. Ground truth is used by the tests for scoring only.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "ttool/core/camera.hpp"
#include "ttool/core/pose.hpp"
#include "ttool/core/triangle_mesh.hpp"
#include "ttool/track/viewpoint_model.hpp"

namespace ttool::test {

// A closed frustum about the z axis from radius r0 at z0 to r1 at z1, with both caps.
void add_frustum(TriangleMesh& mesh, double r0, double r1, double z0, double z1, int segments);

// A cylinder shank (Ø8, z 0..60) and a flat paddle (22 × 2.4, z 55..95): the axis is +z.
const TriangleMesh& spade_bit_mesh();
// Built once per process: 2,562 views, 300-pixel silhouettes (half the default, for test speed).
const track::ViewpointModel& spade_bit_model();
// The TTool camera A from the real data when present, else its values inline.
const Camera& tracking_camera();
// The tool in the lower middle of the image, its axis running away from the camera.
Pose ground_truth_pose();

// Rendered once per process: the tool alone, and the tool with a plate in front hiding all of it.
const cv::Mat& clean_frame();
const cv::Mat& occluded_frame();
// The tool alone at another pose, through another camera, rendered like clean_frame().
cv::Mat render_tool_frame(const Pose& camera_from_model, const Camera& camera);

// The paper's metrics: position error of the bit's tip and base (mm) and the axis angle (degrees).
struct PoseError {
  double tip_mm, base_mm, axis_deg;
};
PoseError pose_error(const Pose& estimate, const Pose& truth);

// A rotation of `degrees` about a random axis and a translation of `mm` along a random direction.
Pose perturbed(const Pose& pose, double mm, double degrees, unsigned seed);

}  // namespace ttool::test
