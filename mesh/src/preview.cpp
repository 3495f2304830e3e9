#include "ttool/mesh/preview.hpp"

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "ttool/core/atomic_file.hpp"
#include "ttool/core/error.hpp"

namespace ttool::mesh {

namespace {

constexpr int kSupersample = 2;  // rendered at twice the size, then averaged down: smooth edges
constexpr int kHeaderLines = 2;

struct View {
  std::string name;
  Eigen::Matrix3d rotation;  // model -> view: x right, y down, z away from the viewer
};

Eigen::Matrix3d rows(const Eigen::Vector3d& right, const Eigen::Vector3d& down) {
  Eigen::Matrix3d r;
  r.row(0) = right.normalized();
  r.row(1) = down.normalized();
  r.row(2) = right.normalized().cross(down.normalized());
  return r;
}

std::vector<View> standard_views() {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d side_y = rows(z, -x);  // looking along -y: the tool axis runs to the right
  const Eigen::Matrix3d side_x = rows(z, -y);  // looking along +x
  const Eigen::Matrix3d tip = rows(x, -y);     // looking down -z onto the tip
  const Eigen::Matrix3d three_quarter =
      Eigen::AngleAxisd(0.45, Eigen::Vector3d::UnitX()).toRotationMatrix() *
      Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitY()).toRotationMatrix() * side_y;
  return {{"side, looking along -y", side_y},
          {"side, looking along +x", side_x},
          {"three-quarter, from the tip side", three_quarter},
          {"tip, looking along -z", tip}};
}

// A round length (1, 2 or 5 times a power of ten) near a quarter of the cell width.
double scale_bar_length(double mm_per_cell_width) {
  const double target = mm_per_cell_width / 4.0;
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * decade <= target) return m * decade;
  }
  return decade;
}

void render_view(const TriangleMesh& mesh, const View& view, cv::Mat& cell) {
  const int w = cell.cols, h = cell.rows;
  std::vector<Eigen::Vector3d> p(mesh.vertices.size());
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = view.rotation * mesh.vertices[i];
    box.extend(p[i]);
  }
  // The model is fitted between the view's name at the top and its scale bar at the bottom.
  const int s = kSupersample;
  const double top = 22.0 * s, bottom = 24.0 * s, side = 0.05 * w;
  const Eigen::Vector3d size = box.sizes().cwiseMax(1e-9);
  const double scale = std::max(1e-9, std::min((w - 2.0 * side) / size.x(), (h - top - bottom) / size.y()));
  const Eigen::Vector3d centre = box.center();
  for (auto& q : p) {
    q.x() = (q.x() - centre.x()) * scale + 0.5 * w;
    q.y() = (q.y() - centre.y()) * scale + top + 0.5 * (h - top - bottom);
  }

  // Light from the viewer's upper left; a little ambient so faces turned away stay readable.
  const Eigen::Vector3d light = Eigen::Vector3d(-0.35, -0.55, -1.0).normalized();
  std::vector<float> depth(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = p[f[0]];
    const Eigen::Vector3d& b = p[f[1]];
    const Eigen::Vector3d& c = p[f[2]];
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    if (std::abs(area) < 1e-12) continue;
    const Eigen::Vector3d normal =
        (view.rotation * (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]))
            .normalized();
    const double lambert = std::max(0.0, normal.dot(light));
    const double shade = 0.22 + 0.78 * lambert;
    const cv::Vec3b colour(static_cast<uchar>(std::min(255.0, 200.0 * shade + 20.0)),
                           static_cast<uchar>(std::min(255.0, 190.0 * shade + 18.0)),
                           static_cast<uchar>(std::min(255.0, 178.0 * shade + 15.0)));
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
    const int x1 = std::min(w - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
    const int y1 = std::min(h - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double px = x + 0.5, py = y + 0.5;
        const double wa = ((b.x() - px) * (c.y() - py) - (b.y() - py) * (c.x() - px)) / area;
        const double wb = ((c.x() - px) * (a.y() - py) - (c.y() - py) * (a.x() - px)) / area;
        const double wc = 1.0 - wa - wb;
        if (wa < 0.0 || wb < 0.0 || wc < 0.0) continue;
        const float z = static_cast<float>(wa * a.z() + wb * b.z() + wc * c.z());
        float& stored = depth[static_cast<std::size_t>(y) * w + x];
        if (z < stored) {
          stored = z;
          cell.at<cv::Vec3b>(y, x) = colour;
        }
      }
    }
  }

  const double bar_mm = scale_bar_length(w / scale);
  const int bar_px = static_cast<int>(std::lround(bar_mm * scale));
  const cv::Scalar ink(40, 40, 40);
  const cv::Point bar_start(w - bar_px - 12 * s, h - 12 * s);
  cv::line(cell, bar_start, bar_start + cv::Point(bar_px, 0), ink, s, cv::LINE_8);
  cv::line(cell, bar_start + cv::Point(0, -3 * s), bar_start + cv::Point(0, 3 * s), ink, s, cv::LINE_8);
  cv::line(cell, bar_start + cv::Point(bar_px, -3 * s), bar_start + cv::Point(bar_px, 3 * s), ink, s, cv::LINE_8);
  cv::putText(cell, fmt::format("{:g} mm", bar_mm), bar_start + cv::Point(0, -6 * s), cv::FONT_HERSHEY_SIMPLEX,
              0.38 * s, ink, 1, cv::LINE_AA);
  cv::putText(cell, view.name, cv::Point(8 * s, 16 * s), cv::FONT_HERSHEY_SIMPLEX, 0.4 * s, ink, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat render_preview(const TriangleMesh& mesh, const PreviewOptions& options) {
  if (options.width < 160 || options.height < 120) {
    throw Error(fmt::format("preview: {}x{} is too small; give at least 160x120 pixels.", options.width, options.height));
  }
  if (mesh.faces.empty()) throw Error("preview: the model has no faces, so there is nothing to draw.");
  const int s = kSupersample;
  const int line_height = 18;
  const int header = line_height * std::max<int>(kHeaderLines, static_cast<int>(options.text.size())) + 8;
  const int body_h = options.height - header;
  const int half_w = options.width / 2;

  // A long, slim model (a bit or a bar along z) gets its two side views across the full width,
  // one above the other, so it is drawn twice as large; the others get a 2×2 grid.
  const Eigen::AlignedBox3d box = [&] {
    Eigen::AlignedBox3d b;
    for (const auto& v : mesh.vertices) b.extend(v);
    return b;
  }();
  const Eigen::Vector3d size = box.sizes();
  const bool slim = size.z() > 3.0 * std::max(size.x(), size.y());
  std::vector<cv::Rect> cells;
  if (slim) {
    const int row_h = std::max(30, body_h / 4);
    cells = {{0, header, options.width, row_h},
             {0, header + row_h, options.width, row_h},
             {0, header + 2 * row_h, half_w, body_h - 2 * row_h},
             {half_w, header + 2 * row_h, half_w, body_h - 2 * row_h}};
  } else {
    const int row_h = std::max(40, body_h / 2);
    cells = {{0, header, half_w, row_h},
             {half_w, header, half_w, row_h},
             {0, header + row_h, half_w, row_h},
             {half_w, header + row_h, half_w, row_h}};
  }

  cv::Mat canvas(options.height * s, options.width * s, CV_8UC3, cv::Scalar(250, 250, 250));
  const std::vector<View> views = standard_views();
  for (std::size_t i = 0; i < views.size(); ++i) {
    const cv::Rect r(cells[i].x * s, cells[i].y * s, cells[i].width * s, cells[i].height * s);
    cv::Mat cell = canvas(r);
    render_view(mesh, views[i], cell);
    cv::rectangle(canvas, r, cv::Scalar(205, 205, 205), s);
  }
  for (std::size_t i = 0; i < options.text.size(); ++i) {
    cv::putText(canvas, options.text[i], cv::Point(8 * s, static_cast<int>(line_height * (i + 1)) * s),
                cv::FONT_HERSHEY_SIMPLEX, (i == 0 ? 0.55 : 0.45) * s, cv::Scalar(20, 20, 20), i == 0 ? 2 : 1,
                cv::LINE_AA);
  }
  cv::Mat image;
  cv::resize(canvas, image, cv::Size(options.width, options.height), 0, 0, cv::INTER_AREA);
  return image;
}

void write_preview_png(const TriangleMesh& mesh, const PreviewOptions& options, const std::filesystem::path& path) {
  const cv::Mat image = render_preview(mesh, options);
  std::vector<uchar> png;
  if (!cv::imencode(".png", image, png)) {
    throw Error(fmt::format("preview: OpenCV could not encode {} as PNG; check the OpenCV installation.",
                            path.string()));
  }
  write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace ttool::mesh
