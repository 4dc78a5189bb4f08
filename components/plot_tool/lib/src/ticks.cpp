#include "vigor/plot_tool/ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vigor::plot_tool {

double nice_number(double x, bool round) {
  const double exponent = std::floor(std::log10(x));
  const double power = std::pow(10.0, exponent);
  const double fraction = x / power;  // in [1, 10)
  double nice;
  if (round) {
    nice = fraction < 1.5    ? 1
           : fraction < 2.25 ? 2
           : fraction < 3.5  ? 2.5
           : fraction < 7.5  ? 5
                             : 10;
  } else {
    nice = fraction <= 1 ? 1 : fraction <= 2 ? 2 : fraction <= 2.5 ? 2.5 : fraction <= 5 ? 5 : 10;
  }
  return nice * power;
}

namespace {

// Digits after the point needed to print every multiple of `step` exactly (up to 1e-9 relative).
int decimals_for(double step) {
  for (int d = 0; d < 12; ++d) {
    const double scaled = step * std::pow(10.0, d);
    if (std::abs(scaled - std::round(scaled)) < 1e-6 * std::max(1.0, scaled)) return d;
  }
  return 12;
}

}  // namespace

Ticks nice_ticks(double low, double high, int target_count, bool extend) {
  if (!std::isfinite(low) || !std::isfinite(high)) low = 0, high = 1;
  if (high < low) std::swap(low, high);
  if (high - low < 1e-12 * std::max(1.0, std::abs(low))) {
    const double half = low == 0 ? 1.0 : std::abs(low) * 0.1;
    low -= half;
    high += half;
  }
  target_count = std::max(2, target_count);
  Ticks t;
  t.step = nice_number((high - low) / (target_count - 1), true);
  const double eps = t.step * 1e-9;
  t.first =
      extend ? std::floor(low / t.step + 1e-9) * t.step : std::ceil(low / t.step - 1e-9) * t.step;
  const double last = extend ? std::ceil(high / t.step - 1e-9) * t.step : high;
  for (int i = 0;; ++i) {
    double v = t.first + i * t.step;
    if (v > last + eps) break;
    if (std::abs(v) < eps) v = 0;  // no "-0"
    t.values.push_back(v);
  }
  t.decimals = decimals_for(t.step);
  return t;
}

std::vector<double> log_ticks(double low, double high) {
  std::vector<double> ticks;
  if (!(low > 0) || !(high > low)) return ticks;
  const int first = static_cast<int>(std::floor(std::log10(low) + 1e-9));
  const int last = static_cast<int>(std::ceil(std::log10(high) - 1e-9));
  const bool fine = last - first < 3;
  for (int e = first; e <= last; ++e) {
    for (double m : fine ? std::vector<double>{1, 2, 5} : std::vector<double>{1}) {
      const double v = m * std::pow(10.0, e);
      if (v >= low * (1 - 1e-9) && v <= high * (1 + 1e-9)) ticks.push_back(v);
    }
  }
  return ticks;
}

std::string tick_label(double value, int decimals) {
  char text[32];
  const double magnitude = std::abs(value);
  if (value != 0 && (magnitude >= 1e6 || magnitude < 1e-4)) {
    std::snprintf(text, sizeof text, "%.0e", value);
  } else if (decimals > 6) {
    std::snprintf(text, sizeof text, "%g", value);
  } else {
    std::snprintf(text, sizeof text, "%.*f", decimals, value);
  }
  return text;
}

}  // namespace vigor::plot_tool
