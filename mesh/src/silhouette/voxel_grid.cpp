#include "voxel_grid.hpp"

#include <tbb/parallel_for.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

namespace ttool::mesh {

VoxelGrid grid_over(const Eigen::AlignedBox3d& box, double size) {
  VoxelGrid grid;
  grid.size = size;
  const Eigen::Vector3d extent = box.sizes();
  grid.nx = std::max(1, static_cast<int>(std::ceil(extent.x() / size)));
  grid.ny = std::max(1, static_cast<int>(std::ceil(extent.y() / size)));
  grid.nz = std::max(1, static_cast<int>(std::ceil(extent.z() / size)));
  grid.origin = box.min() + 0.5 * Eigen::Vector3d::Constant(size);
  return grid;
}

double footprint_px(const Camera& camera, double size, double z) {
  return std::max(camera.fx(), camera.fy()) * 0.5 * std::sqrt(3.0) * size / z;
}

std::optional<ViewPixel> pixel_in_view(const ViewEvidence& view, const Eigen::Vector3d& point) {
  const Eigen::Vector3d p_cam = view.camera_from_world * point;
  if (p_cam.z() <= 0.0) return std::nullopt;
  const auto pixel = view.camera->project(p_cam);
  if (!pixel) return std::nullopt;
  ViewPixel out{static_cast<int>(std::lround(pixel->x())), static_cast<int>(std::lround(pixel->y())), p_cam.z()};
  if (out.u < 0 || out.v < 0 || out.u >= view.camera->width() || out.v >= view.camera->height()) return std::nullopt;
  return out;
}

std::vector<cv::Mat> project_voxels(const VoxelGrid& grid, const std::vector<std::uint8_t>& kept,
                                    const std::vector<ViewEvidence>& views, double margin_px) {
  std::vector<cv::Mat> masks(views.size());
  tbb::parallel_for(std::size_t{0}, views.size(), [&](std::size_t v) {
    const Camera& camera = *views[v].camera;
    cv::Mat mask = cv::Mat::zeros(camera.height(), camera.width(), CV_8UC1);
    for (int k = 0; k < grid.nz; ++k) {
      for (int j = 0; j < grid.ny; ++j) {
        for (int i = 0; i < grid.nx; ++i) {
          if (!kept[grid.index(i, j, k)]) continue;
          const Eigen::Vector3d p_cam = views[v].camera_from_world * grid.centre(i, j, k);
          if (p_cam.z() <= 0.0) continue;
          const auto pixel = camera.project(p_cam);
          if (!pixel) continue;
          const double radius = footprint_px(camera, grid.size, p_cam.z()) + margin_px;
          if (pixel->x() < -radius || pixel->y() < -radius || pixel->x() > camera.width() + radius ||
              pixel->y() > camera.height() + radius) {
            continue;
          }
          cv::circle(mask, cv::Point(static_cast<int>(std::lround(pixel->x())), static_cast<int>(std::lround(pixel->y()))),
                     static_cast<int>(std::ceil(radius)), cv::Scalar(255), cv::FILLED);
        }
      }
    }
    masks[v] = mask;
  });
  return masks;
}

}  // namespace ttool::mesh
