#include "test_silhouette_synthetic.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>

namespace ttool::test {

namespace {
constexpr double kPxPerMm = 5.0;
constexpr double kMargin = 10.0;
constexpr double kSquare = 20.0;
}  // namespace

mesh::BoardAppearance checker_board() {
  mesh::BoardAppearance board;
  const int width = static_cast<int>((6 * kSquare + 2 * kMargin) * kPxPerMm);
  const int height = static_cast<int>((8 * kSquare + 2 * kMargin) * kPxPerMm);
  board.gray = cv::Mat(height, width, CV_8UC1, cv::Scalar(255));
  for (int r = 0; r < 8; ++r) {
    for (int c = 0; c < 6; ++c) {
      if ((r + c) % 2 != 0) continue;
      const int x0 = static_cast<int>((kMargin + c * kSquare) * kPxPerMm);
      const int y0 = static_cast<int>((kMargin + r * kSquare) * kPxPerMm);
      board.gray(cv::Rect(x0, y0, static_cast<int>(kSquare * kPxPerMm), static_cast<int>(kSquare * kPxPerMm))).setTo(0);
    }
  }
  board.pixels_per_mm = kPxPerMm;
  board.origin_px = Eigen::Vector2d::Constant(kMargin * kPxPerMm - 0.5);
  board.page_mm = Eigen::AlignedBox2d(Eigen::Vector2d(-kMargin, -kMargin),
                                      Eigen::Vector2d(6 * kSquare + kMargin, 8 * kSquare + kMargin));
  return board;
}

Eigen::Isometry3d camera_looking_at_board(double elevation_deg, double azimuth_deg, double distance_mm) {
  const double e = elevation_deg * M_PI / 180.0;
  const double a = azimuth_deg * M_PI / 180.0;
  const Eigen::Vector3d target(60.0, 80.0, -30.0);
  const Eigen::Vector3d eye = target + distance_mm * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), -std::sin(e));
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d up(0.0, 0.0, -1.0);
  const Eigen::Vector3d x = z.cross(up).normalized();  // right in the image, so y (down) = z × x
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d world_from_camera = Eigen::Isometry3d::Identity();
  world_from_camera.linear().col(0) = x;
  world_from_camera.linear().col(1) = y;
  world_from_camera.linear().col(2) = z;
  world_from_camera.translation() = eye;
  return world_from_camera.inverse();
}

SyntheticScene photograph(const Eigen::Isometry3d& camera_from_world, double radius_mm, double height_mm, double white,
                          double black, cv::Vec3b table_bgr, const Eigen::AlignedBox2d& shadow_mm, double shadow_factor) {
  SyntheticScene scene;
  scene.camera_from_world = camera_from_world;
  scene.board = checker_board();
  const Camera& camera = scene.camera;
  // Board mm → image: K [r1 r2 t]; raster pixel → board mm: (p - origin) / ppm.
  const Eigen::Matrix3d R = camera_from_world.linear();
  Eigen::Matrix3d board_to_image;
  board_to_image.col(0) = R.col(0);
  board_to_image.col(1) = R.col(1);
  board_to_image.col(2) = camera_from_world.translation();
  board_to_image = camera.K() * board_to_image;
  Eigen::Matrix3d raster_to_board = Eigen::Matrix3d::Identity();
  raster_to_board(0, 0) = raster_to_board(1, 1) = 1.0 / kPxPerMm;
  raster_to_board(0, 2) = raster_to_board(1, 2) = -(kMargin * kPxPerMm - 0.5) / kPxPerMm;
  const Eigen::Matrix3d h = board_to_image * raster_to_board;
  cv::Mat H(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) H.at<double>(r, c) = h(r, c);
  cv::Mat print;
  scene.board.gray.convertTo(print, CV_32F, (white - black) / 255.0, black);
  cv::Mat page_gray, coverage;
  cv::warpPerspective(print, page_gray, H, cv::Size(camera.width(), camera.height()), cv::INTER_AREA, cv::BORDER_CONSTANT, 0);
  cv::warpPerspective(cv::Mat(print.size(), CV_32F, cv::Scalar(1.0)), coverage, H, cv::Size(camera.width(), camera.height()),
                      cv::INTER_LINEAR, cv::BORDER_CONSTANT, 0);
  scene.photo = cv::Mat(camera.height(), camera.width(), CV_8UC3);
  scene.truth = cv::Mat::zeros(camera.height(), camera.width(), CV_8UC1);
  const Eigen::Isometry3d world_from_camera = camera_from_world.inverse();
  const Eigen::Vector3d origin = world_from_camera.translation();
  const Eigen::Vector2d axis(60.0, 80.0);
  for (int v = 0; v < camera.height(); ++v) {
    for (int u = 0; u < camera.width(); ++u) {
      const float c = coverage.at<float>(v, u);
      cv::Vec3f colour;
      // warpPerspective already weighted the print by its coverage (border 0): add the table's share.
      for (int k = 0; k < 3; ++k) colour[k] = page_gray.at<float>(v, u) + (1 - c) * table_bgr[k];
      if (!shadow_mm.isEmpty()) {
        const Eigen::Vector3d d = world_from_camera.linear() * camera.unproject(Eigen::Vector2d(u, v)).value();
        if (d.z() > 0.0) {
          const Eigen::Vector3d on_plane = origin + (-origin.z() / d.z()) * d;
          if (shadow_mm.contains(on_plane.head<2>())) colour *= static_cast<float>(shadow_factor);
        }
      }
      // The cylinder |(x, y) - axis| = r, -height <= z <= 0: nearest hit along the pixel's ray.
      if (radius_mm > 0.0) {
        const Eigen::Vector3d d = world_from_camera.linear() * camera.unproject(Eigen::Vector2d(u, v)).value();
        const Eigen::Vector2d o2 = origin.head<2>() - axis;
        const Eigen::Vector2d d2 = d.head<2>();
        const double a = d2.squaredNorm(), b = 2.0 * o2.dot(d2), cc = o2.squaredNorm() - radius_mm * radius_mm;
        const double disc = b * b - 4 * a * cc;
        double t_hit = -1.0;
        if (disc >= 0.0 && a > 0.0) {
          const double t = (-b - std::sqrt(disc)) / (2 * a);
          const double z = origin.z() + t * d.z();
          if (t > 0.0 && z >= -height_mm && z <= 0.0) t_hit = t;
        }
        // The top cap, seen from above.
        if (t_hit < 0.0 && d.z() > 0.0) {
          const double t = (-height_mm - origin.z()) / d.z();
          if (t > 0.0 && ((origin + t * d).head<2>() - axis).norm() <= radius_mm) t_hit = t;
        }
        if (t_hit > 0.0) {
          const double z = -(origin.z() + t_hit * d.z());
          const double shade = 0.5 + 0.5 * std::sin(z / 9.0);
          colour = cv::Vec3f(static_cast<float>(70 + 120 * shade), static_cast<float>(90 + 60 * shade), static_cast<float>(120 + 40 * (1 - shade)));
          scene.truth.at<std::uint8_t>(v, u) = 255;
        }
      }
      for (int k = 0; k < 3; ++k) scene.photo.at<cv::Vec3b>(v, u)[k] = cv::saturate_cast<std::uint8_t>(colour[k]);
    }
  }
  return scene;
}

double iou(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero((a > 127) & (b > 127));
  const double uni = cv::countNonZero((a > 127) | (b > 127));
  return uni > 0 ? inter / uni : 1.0;
}

}  // namespace ttool::test
