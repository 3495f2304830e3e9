#pragma once
#include <Eigen/Core>
#include <vector>

namespace ttool::render {

// A piecewise-constant density on [0, 1) with one bin per weight, sampled by inverting its
// cumulative distribution (monotone in u, so stratified numbers stay stratified). A guide table
// (Chen & Asau's cutpoint method) starts each search next to the answer: O(1) on average.
class Distribution1D {
 public:
  explicit Distribution1D(std::vector<float> weights);

  struct Sample {
    float x;    // in [0, 1)
    float pdf;  // density at x
    int bin;
  };
  Sample sample(float u) const;
  float pdf(float x) const;
  float bin_density(int bin) const { return density_[bin]; }  // what pdf() returns inside the bin
  int size() const { return static_cast<int>(density_.size()); }
  double integral() const { return integral_; }  // mean weight

 private:
  std::vector<float> cdf_;      // size() + 1 entries, cdf_[0] = 0, cdf_.back() = 1
  std::vector<float> density_;  // per bin: its probability × size()
  std::vector<int> guide_;      // guide_[k]: the bin holding u = k / guide_.size()
  double integral_;
};

}  // namespace ttool::render
