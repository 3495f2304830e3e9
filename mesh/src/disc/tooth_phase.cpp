// The candidate tooth counts come from the outline's spectrum rather than from counting tips,
// because a scanned blade's tips come out blunted unevenly and the stand hides a chord of the rim;
// the phase is a vote of the tips (each tooth's farthest point, its cutting corner) taken modulo
// the pitch, so no single blunted tooth decides it.
#include "tooth_phase.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <complex>

#include "median.hpp"

namespace ttool::mesh {

namespace {

constexpr int kSectors = 1440;     // 0.25°: a 24-tooth pitch spans 60
constexpr int kFewestTeeth = 6;    // below this the "teeth" are the stand's gap and the blade's wobble
constexpr int kMostTeeth = 200;    // pitch 1.8°, still 7 sectors
constexpr double kRimShare = 0.9;  // of the median outline radius; the stand's chord lies far inside
constexpr double kClearPeak = 4.0; // a candidate tooth frequency against the median of all
constexpr std::size_t kCandidates = 5;
constexpr double kRayleighZ = 4.6; // tips in step by chance with p < 0.01
constexpr double kHarmonicShare = 0.5;
constexpr double kInStep = 0.5;    // mean resultant length of the tips' phases
constexpr int kFewestTips = 6;

double wrapped(double a) { return std::remainder(a, 2.0 * M_PI); }

}  // namespace

std::optional<ToothPhase> tooth_phase(const TriangleMesh& mesh, const Eigen::Vector3d& centre,
                                      const Eigen::Vector3d& axis, const Eigen::Vector3d& u, double reference_rad) {
  const Eigen::Vector3d n = axis.normalized();
  const Eigen::Vector3d e1 = (u - u.dot(n) * n).normalized();
  const Eigen::Vector3d e2 = n.cross(e1);
  std::vector<double> radius(kSectors, -1.0), angle(kSectors, 0.0);
  auto add = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - centre;
    const double x = d.dot(e1), y = d.dot(e2);
    const double a = std::atan2(y, x);
    const int s = std::clamp(static_cast<int>(std::floor((a + M_PI) / (2.0 * M_PI) * kSectors)), 0, kSectors - 1);
    const double r = std::hypot(x, y);
    if (r > radius[s]) {
      radius[s] = r;
      angle[s] = a;
    }
  };
  double reach = 0.0;
  for (const auto& v : mesh.vertices) reach = std::max(reach, (v - centre).norm());
  const double step = 0.5 * 2.0 * M_PI * reach / kSectors;  // two samples a sector at the rim
  for (const auto& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& a = mesh.vertices[f[k]];
      const Eigen::Vector3d& b = mesh.vertices[f[(k + 1) % 3]];
      if (f[k] > f[(k + 1) % 3]) continue;  // each edge of a closed mesh once
      const int samples = static_cast<int>(std::ceil((b - a).norm() / step));
      for (int i = 0; i <= samples; ++i) add(a + (b - a) * (static_cast<double>(i) / std::max(1, samples)));
    }
  }
  std::vector<double> seen;
  for (double r : radius)
    if (r >= 0.0) seen.push_back(r);
  if (seen.size() < kSectors / 4) return std::nullopt;
  const double floor_radius = kRimShare * median_of(seen);
  std::vector<int> rim;
  double mean = 0.0;
  for (int s = 0; s < kSectors; ++s) {
    if (radius[s] >= floor_radius) {
      rim.push_back(s);
      mean += radius[s];
    }
  }
  mean /= static_cast<double>(rim.size());

  std::vector<double> power(kMostTeeth + 1, 0.0);
  for (int teeth = kFewestTeeth; teeth <= kMostTeeth; ++teeth) {
    std::complex<double> sum = 0.0;
    for (int s : rim) sum += (radius[s] - mean) * std::polar(1.0, teeth * angle[s]);
    power[teeth] = std::abs(sum);
  }
  const double typical = median_of(std::vector<double>(power.begin() + kFewestTeeth, power.end()));
  std::vector<int> candidates;
  for (int teeth = kFewestTeeth; teeth <= kMostTeeth; ++teeth)
    if (power[teeth] > kClearPeak * typical) candidates.push_back(teeth);
  std::sort(candidates.begin(), candidates.end(), [&](int a, int b) { return power[a] > power[b]; });
  if (candidates.size() > kCandidates) candidates.resize(kCandidates);

  // Of the strongest frequencies, the count whose tips stand most in step (Rayleigh's Z): on a
  // blunted scan the rim's bumps and the stand's gap can outweigh the teeth in the spectrum, but
  // not in where the tips are.
  struct Vote {
    int teeth = 0, tips = 0;
    std::complex<double> sum = 0.0;
    double z() const { return tips > 0 ? std::norm(sum) / tips : 0.0; }
  };
  std::vector<Vote> votes;
  for (int teeth : candidates) {
    const int window = std::max(1, kSectors / (3 * teeth));  // tips: the farthest within a third of a pitch
    Vote vote;
    vote.teeth = teeth;
    for (int s : rim) {
      bool tip = true;
      for (int d = -window; d <= window && tip; ++d)
        if (d != 0 && radius[(s + d + kSectors) % kSectors] > radius[s]) tip = false;
      if (!tip) continue;
      vote.sum += std::polar(1.0, teeth * angle[s]);
      ++vote.tips;
    }
    if (vote.tips >= kFewestTips) votes.push_back(vote);
  }
  if (votes.empty()) return std::nullopt;
  Vote best = *std::max_element(votes.begin(), votes.end(), [](const Vote& a, const Vote& b) { return a.z() < b.z(); });
  // A multiple of the tooth count puts the same tips in step too; the teeth are the fundamental.
  for (const Vote& v : votes)
    if (v.teeth < best.teeth && best.teeth % v.teeth == 0 && v.z() >= kHarmonicShare * best.z()) best = v;
  // Every vote has kFewestTips tips or more.
  if (!(best.z() >= kRayleighZ)) return std::nullopt;
  const double in_step = std::abs(best.sum) / best.tips;
  if (!(in_step >= kInStep)) return std::nullopt;
  const double pitch = 2.0 * M_PI / best.teeth;
  const double phase = std::arg(best.sum) / best.teeth;
  ToothPhase result;
  result.teeth = best.teeth;
  result.angle_rad = wrapped(phase + std::round(wrapped(reference_rad - phase) / pitch) * pitch);
  result.spread_rad = std::sqrt(-2.0 * std::log(in_step)) / best.teeth;
  result.tips = best.tips;
  return result;
}

}  // namespace ttool::mesh
