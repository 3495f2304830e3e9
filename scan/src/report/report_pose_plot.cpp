#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "ttool/scan/scan_report.hpp"

namespace ttool::scan::report {

namespace {

constexpr double kPanelWidth = 540.0;
constexpr double kPanelHeight = 440.0;
constexpr double kMargin = 28.0;   // inside a panel, around the drawing
constexpr double kTitle = 22.0;    // a panel's heading above the drawing
constexpr double kLegend = 44.0;   // below both panels

struct CameraGlyph {
  std::string name;
  Eigen::Vector3d centre;
  Eigen::Vector3d axis_end;                // the centre plus the viewing direction
  std::array<Eigen::Vector3d, 4> corners;  // the image corners' rays at the frustum depth
};

// A panel maps board-frame points to its pixels: top view (x, y), side view (x, z with −z up).
struct Panel {
  std::string title;
  bool side = false;
  double x0 = 0.0;  // the panel's left edge in the SVG
  double scale = 1.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();

  Eigen::Vector2d plane(const Eigen::Vector3d& p) const { return side ? Eigen::Vector2d(p.x(), p.z()) : p.head<2>(); }
  Eigen::Vector2d to_svg(const Eigen::Vector3d& p) const { return plane(p) * scale + offset; }

  void fit(const Eigen::AlignedBox2d& box) {
    const Eigen::Vector2d size = box.sizes().cwiseMax(1e-6);
    const double w = kPanelWidth - 2.0 * kMargin, h = kPanelHeight - kTitle - 2.0 * kMargin;
    scale = std::min(w / size.x(), h / size.y());
    const Eigen::Vector2d centre(x0 + 0.5 * kPanelWidth, 0.5 * (kTitle + kPanelHeight));
    offset = centre - box.center() * scale;
  }
};

std::string pt(const Eigen::Vector2d& p) { return fmt::format("{:.2f},{:.2f}", p.x(), p.y()); }

// The ray through a pixel in camera coordinates, exact through the lens where it is valid.
Eigen::Vector3d pixel_ray(const Camera& camera, const Eigen::Vector2d& pixel) {
  if (auto ray = camera.unproject(pixel)) return *ray / std::max(1e-9, ray->z());
  const Eigen::Vector3d linear = camera.K().inverse() * pixel.homogeneous();
  return linear / linear.z();
}

std::vector<CameraGlyph> camera_glyphs(const ReportInput& input, double frustum_depth) {
  std::vector<CameraGlyph> glyphs;
  for (const auto& view : input.views) {
    if (!view.registered) continue;
    const Eigen::Isometry3d world_from_camera = view.camera_from_world.inverse();
    CameraGlyph g;
    g.name = view.name;
    g.centre = world_from_camera.translation();
    g.axis_end = world_from_camera * Eigen::Vector3d(0.0, 0.0, 1.5 * frustum_depth);
    const double w = view.camera ? view.camera->width() - 0.5 : 1.0;
    const double h = view.camera ? view.camera->height() - 0.5 : 1.0;
    const std::array<Eigen::Vector2d, 4> pixels{Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(w, -0.5),
                                                Eigen::Vector2d(w, h), Eigen::Vector2d(-0.5, h)};
    for (int i = 0; i < 4; ++i) {
      // Without intrinsics the frustum is a nominal 60° square: the pose is still worth seeing.
      const Eigen::Vector3d ray = view.camera ? pixel_ray(*view.camera, pixels[i])
                                              : Eigen::Vector3d(i == 1 || i == 2 ? 0.58 : -0.58,
                                                                i >= 2 ? 0.58 : -0.58, 1.0);
      g.corners[i] = world_from_camera * (ray * frustum_depth);
    }
    glyphs.push_back(g);
  }
  return glyphs;
}

std::vector<Eigen::Vector3d> page_corners(const ReportInput& input) {
  if (!input.board_page_mm) return {};
  const auto& b = *input.board_page_mm;
  return {{b.min().x(), b.min().y(), 0.0},
          {b.max().x(), b.min().y(), 0.0},
          {b.max().x(), b.max().y(), 0.0},
          {b.min().x(), b.max().y(), 0.0}};
}

std::vector<Eigen::Vector3d> model_points(const ReportInput& input) {
  std::vector<Eigen::Vector3d> points;
  if (!input.board_from_model) return points;
  points.reserve(input.model.vertices.size());
  for (const auto& v : input.model.vertices) points.push_back(*input.board_from_model * v);
  return points;
}

// A round length (1, 2 or 5 times a power of ten) near a fifth of `span`.
double round_length(double span) {
  const double target = std::max(1e-6, span / 5.0);
  const double decade = std::pow(10.0, std::floor(std::log10(target)));
  for (double m : {5.0, 2.0, 1.0}) {
    if (m * decade <= target) return m * decade;
  }
  return decade;
}

void draw_panel(std::string& svg, const Panel& panel, const std::vector<Eigen::Vector3d>& page,
                const std::vector<Eigen::Vector3d>& board_points, const std::vector<Eigen::Vector3d>& model,
                const std::vector<CameraGlyph>& cameras) {
  svg += fmt::format("<rect x=\"{:.2f}\" y=\"0\" width=\"{:.2f}\" height=\"{:.2f}\" fill=\"#fbfbfb\" stroke=\"#d0d0d0\"/>\n",
                     panel.x0 + 2.0, kPanelWidth - 4.0, kPanelHeight);
  svg += fmt::format("<text x=\"{:.2f}\" y=\"16\" font-size=\"13\" font-weight=\"bold\">{}</text>\n", panel.x0 + 10.0,
                     html_escape(panel.title));
  if (!page.empty()) {
    if (panel.side) {
      // Seen from the side the page is a line at z = 0.
      double lo = page[0].x(), hi = page[0].x();
      for (const auto& p : page) lo = std::min(lo, p.x()), hi = std::max(hi, p.x());
      svg += fmt::format("<line class=\"board\" x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" "
                         "stroke=\"#777\" stroke-width=\"3\"/>\n",
                         panel.to_svg({lo, 0, 0}).x(), panel.to_svg({lo, 0, 0}).y(), panel.to_svg({hi, 0, 0}).x(),
                         panel.to_svg({hi, 0, 0}).y());
    } else {
      std::string points;
      for (const auto& p : page) points += pt(panel.to_svg(p)) + " ";
      svg += fmt::format("<polygon class=\"board\" points=\"{}\" fill=\"#ececec\" stroke=\"#777\"/>\n", points);
    }
  }
  for (const auto& p : board_points) {
    const Eigen::Vector2d q = panel.to_svg(p);
    svg += fmt::format("<circle class=\"corner\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"1.6\" fill=\"#333\"/>\n", q.x(), q.y());
  }
  if (model.size() >= 3) {
    std::vector<cv::Point2f> flat;
    flat.reserve(model.size());
    for (const auto& p : model) {
      const Eigen::Vector2d q = panel.to_svg(p);
      flat.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()));
    }
    std::vector<cv::Point2f> hull;
    cv::convexHull(flat, hull);
    std::string points;
    for (const auto& h : hull) points += fmt::format("{:.2f},{:.2f} ", h.x, h.y);
    svg += fmt::format("<polygon class=\"model\" points=\"{}\" fill=\"#f0a030\" stroke=\"#b06000\"/>\n", points);
  }
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    const auto& c = cameras[i];
    const Eigen::Vector2d o = panel.to_svg(c.centre);
    svg += fmt::format("<g class=\"camera\" data-name=\"{}\">\n", html_escape(c.name));
    std::string rim;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d q = panel.to_svg(c.corners[k]);
      rim += pt(q) + " ";
      svg += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"#6f8fc8\" "
                         "stroke-width=\"0.6\"/>\n",
                         o.x(), o.y(), q.x(), q.y());
    }
    svg += fmt::format("<polygon points=\"{}\" fill=\"#2f5fb0\" fill-opacity=\"0.12\" stroke=\"#6f8fc8\" "
                       "stroke-width=\"0.6\"/>\n",
                       rim);
    const Eigen::Vector2d a = panel.to_svg(c.axis_end);
    svg += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"#c03030\" "
                       "stroke-width=\"1.2\"/>\n",
                       o.x(), o.y(), a.x(), a.y());
    svg += fmt::format("<circle cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"3\" fill=\"#2f5fb0\"/>\n", o.x(), o.y());
    svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"9\" fill=\"#2f5fb0\">{}</text>\n</g>\n", o.x() + 4,
                       o.y() - 4, i + 1);
  }
  // A scale bar in the panel's bottom-left corner.
  const double bar_mm = round_length((kPanelWidth - 2.0 * kMargin) / panel.scale);
  const double bar_px = bar_mm * panel.scale;
  const double bx = panel.x0 + 14.0, by = kPanelHeight - 10.0;
  svg += fmt::format("<line x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"#222\" stroke-width=\"2\"/>\n",
                     bx, by, bx + bar_px, by);
  svg += fmt::format("<text x=\"{:.2f}\" y=\"{:.2f}\" font-size=\"11\">{:g} mm</text>\n", bx + bar_px + 6.0, by + 4.0,
                     bar_mm);
}

}  // namespace

std::string camera_pose_svg(const ReportInput& input) {
  const std::vector<Eigen::Vector3d> page = page_corners(input);
  const std::vector<Eigen::Vector3d> model = model_points(input);

  // The frustums are drawn at an eighth of the scene's size, so they read as directions
  // without hiding the board.
  Eigen::AlignedBox3d scene;
  for (const auto& p : page) scene.extend(p);
  for (const auto& p : input.board_points_mm) scene.extend(p);
  for (const auto& p : model) scene.extend(p);
  for (const auto& v : input.views) {
    if (v.registered) scene.extend(v.camera_from_world.inverse().translation());
  }
  if (scene.isEmpty()) scene.extend(Eigen::Vector3d::Zero());
  const double frustum_depth = std::max(1.0, 0.125 * scene.sizes().maxCoeff());
  const std::vector<CameraGlyph> cameras = camera_glyphs(input, frustum_depth);

  Panel top{"Top view (looking onto the board, x right, y down)", false, 0.0};
  Panel side{"Side view (x right, height above the board up)", true, kPanelWidth};
  for (Panel* panel : {&top, &side}) {
    Eigen::AlignedBox2d box;
    auto add = [&](const Eigen::Vector3d& p) { box.extend(panel->plane(p)); };
    for (const auto& p : page) add(p);
    for (const auto& p : input.board_points_mm) add(p);
    for (const auto& p : model) add(p);
    for (const auto& c : cameras) {
      add(c.centre);
      add(c.axis_end);
      for (const auto& k : c.corners) add(k);
    }
    if (box.isEmpty()) box.extend(Eigen::Vector2d::Zero());
    panel->fit(box);
  }

  int unregistered = 0;
  for (const auto& v : input.views) unregistered += v.registered ? 0 : 1;

  const double width = 2.0 * kPanelWidth, height = kPanelHeight + kLegend;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" viewBox=\"0 0 {0:.0f} {1:.0f}\" "
      "font-family=\"sans-serif\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
      width, height);
  draw_panel(svg, top, page, input.board_points_mm, model, cameras);
  draw_panel(svg, side, page, input.board_points_mm, model, cameras);
  const double ly = kPanelHeight + 18.0;
  svg += fmt::format("<circle cx=\"14\" cy=\"{:.2f}\" r=\"3\" fill=\"#2f5fb0\"/>\n", ly - 4.0);
  svg += fmt::format(
      "<text x=\"22\" y=\"{:.2f}\" font-size=\"12\">{} registered camera{}: centre, frustum, viewing direction "
      "(red); numbered in photo order</text>\n",
      ly, cameras.size(), cameras.size() == 1 ? "" : "s");
  svg += fmt::format("<text x=\"22\" y=\"{:.2f}\" font-size=\"12\">{} photo{} not registered (no pose, not drawn); "
                     "grey: the board page and its corners{}</text>\n",
                     ly + 18.0, unregistered, unregistered == 1 ? "" : "s",
                     model.empty() ? "" : "; orange: the model's outline");
  svg += "</svg>\n";
  return svg;
}

}  // namespace ttool::scan::report
