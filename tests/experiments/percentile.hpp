#pragma once
// The experiments' percentile: the value at the nearest rank p·(n−1), rounded half up, of the
// sorted values; `empty` when there are none.
#include <algorithm>
#include <vector>

namespace vigor::experiments {

inline double percentile(std::vector<double> v, double p, double empty = 0) {
  if (v.empty()) return empty;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

}  // namespace vigor::experiments
