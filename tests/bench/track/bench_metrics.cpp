#include "bench_metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <thread>

#include "ttool/core/error.hpp"

namespace ttool::bench {

FrameError frame_error(const Pose& estimate, const Pose& truth, const ToolAxis& axis) {
  const Eigen::Vector3d tip(0.0, 0.0, axis.tip_z_mm), base(0.0, 0.0, axis.base_z_mm);
  const Eigen::Vector3d a = estimate.linear().col(2), b = truth.linear().col(2);
  FrameError e;
  e.tip_mm = (estimate * tip - truth * tip).norm();
  e.base_mm = (estimate * base - truth * base).norm();
  e.axis_deg = std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / M_PI;
  e.axial_mm = b.dot(estimate * base - truth * base);
  return e;
}

bool frame_succeeds(const FrameError& error) { return error.tip_mm <= 2.0 && error.base_mm <= 2.0 && error.axis_deg <= 2.0; }

double mean(const std::vector<double>& values) {
  if (values.empty()) return 0.0;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double at = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(at));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (at - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

std::map<std::string, PublishedErrors> read_ttool_results(const std::filesystem::path& csv) {
  std::ifstream in(csv);
  if (!in) throw Error(fmt::format("{} cannot be read; pass --real-data with TTool's ttool/eval_results.csv.", csv.string()));
  std::string line;
  std::getline(in, line);
  if (line.rfind("Name,Mean_Position_Error,Base_Position_Error,Tip_Position_Error,Rotation_Error", 0) != 0)
    throw Error(fmt::format("{} does not start with TTool's eval_results.csv header; pass the file from ibois-epfl/TTool.", csv.string()));
  std::map<std::string, PublishedErrors> out;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream row(line);
    std::string name, field;
    std::getline(row, name, ',');
    std::vector<double> numbers;
    while (std::getline(row, field, ',')) numbers.push_back(std::stod(field));
    if (numbers.size() != 4) throw Error(fmt::format("{}: the row `{}` does not have 5 fields; pass TTool's original file.", csv.string(), line));
    PublishedErrors& p = out[name];
    // Running sums first, divided at the end.
    p.base_mm += numbers[1];
    p.tip_mm += numbers[2];
    p.axis_deg += numbers[3];
    ++p.sessions;
  }
  for (auto& [name, p] : out) {
    p.base_mm /= p.sessions;
    p.tip_mm /= p.sessions;
    p.axis_deg /= p.sessions;
  }
  return out;
}

double load_average() {
  std::ifstream in("/proc/loadavg");
  double one = 0.0;
  in >> one;
  return one;
}

std::string machine_description() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpu, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  std::ifstream loadavg("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  loadavg >> a >> b >> c;
  return fmt::format("{}, {} cores, load average {:.2f} {:.2f} {:.2f}", model, std::thread::hardware_concurrency(), a, b, c);
}

}  // namespace ttool::bench
