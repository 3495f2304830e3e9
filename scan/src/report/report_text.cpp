#include <fmt/format.h>

#include "ttool/scan/scan_report.hpp"

namespace ttool::scan {

namespace report {

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace report

std::vector<ReportCheck> mesh_qa_checks(const MeshQA& qa) {
  using V = ReportCheck::Verdict;
  auto judged = [](bool ok) { return ok ? V::pass : V::fail; };
  const Eigen::Vector3d size = qa.bbox_max - qa.bbox_min;
  return {
      {"closed (no border edges)", qa.closed ? "yes" : "no", judged(qa.closed)},
      {"manifold", qa.manifold ? "yes" : "no", judged(qa.manifold)},
      {"self-intersections", qa.self_intersections ? "found" : "none", judged(!qa.self_intersections)},
      {"orientation", qa.outward ? "outward" : "not outward", judged(qa.outward)},
      {"volume", fmt::format("{:.1f} mm³", qa.volume_mm3), judged(qa.volume_mm3 > 0.0)},
      {"area", fmt::format("{:.1f} mm²", qa.area_mm2), V::info},
      {"size (x × y × z)", fmt::format("{:.2f} × {:.2f} × {:.2f} mm", size.x(), size.y(), size.z()), V::info},
      {"triangles", fmt::format("{}", qa.triangles), V::info},
      {"vertices", fmt::format("{}", qa.vertices), V::info},
  };
}

}  // namespace ttool::scan
