#pragma once
// The upper median of a set of values (taken by value: nth_element reorders it). The values must
// not be empty.
#include <algorithm>
#include <vector>

namespace ttool::mesh {

inline double median_of(std::vector<double> values) {
  std::nth_element(values.begin(), values.begin() + static_cast<long>(values.size() / 2), values.end());
  return values[values.size() / 2];
}

}  // namespace ttool::mesh
