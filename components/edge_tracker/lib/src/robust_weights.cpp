#include "vigor/edge_tracker/robust_weights.hpp"

#include <algorithm>
#include <cmath>

namespace vigor::edge_tracker {

namespace {

// Median of v, reordering it.
double median_in_place(std::vector<double>& v) {
  const size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<long>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<long>(mid));
  return 0.5 * (lower + upper);
}

}  // namespace

double tukey_weight(double residual, double c) {
  const double u = residual / c;
  if (!(std::abs(u) < 1.0)) return 0.0;
  const double a = 1.0 - u * u;
  return a * a;
}

double robust_sigma(const std::vector<double>& residuals, double floor) {
  std::vector<double> scratch = residuals;
  return robust_sigma_in_place(scratch, floor);
}

double robust_sigma_in_place(std::vector<double>& residuals, double floor) {
  if (residuals.empty()) return floor;
  const double m = median_in_place(residuals);
  for (double& r : residuals) r = std::abs(r - m);
  return std::max(floor, kMadToSigma * median_in_place(residuals));
}

}  // namespace vigor::edge_tracker
