#include "vigor/topic_tool/rate_stats.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vigor::topic_tool {

RateStats::RateStats(size_t window) : window_(window) {
  if (window < 1) throw std::invalid_argument("rate window must hold at least 1 interval");
}

void RateStats::add(int64_t time_ns) {
  ++total_;
  if (!times_.empty() && time_ns < times_.back()) times_.clear();
  times_.push_back(time_ns);
  while (times_.size() > window_ + 1) times_.pop_front();
}

std::optional<RateReport> RateStats::report() const {
  if (times_.size() < 2) return std::nullopt;
  RateReport r;
  r.intervals = times_.size() - 1;
  r.min_s = INFINITY;
  r.max_s = 0;
  auto interval = [&](size_t i) { return (times_[i] - times_[i - 1]) * 1e-9; };
  double sum = 0;
  for (size_t i = 1; i < times_.size(); ++i) {
    const double dt = interval(i);
    sum += dt;
    r.min_s = std::min(r.min_s, dt);
    r.max_s = std::max(r.max_s, dt);
  }
  r.mean_s = sum / r.intervals;
  double squares = 0;  // second pass: no cancellation when the jitter is tiny
  for (size_t i = 1; i < times_.size(); ++i) squares += std::pow(interval(i) - r.mean_s, 2);
  r.std_s = std::sqrt(squares / r.intervals);
  r.rate_hz = r.mean_s > 0 ? 1.0 / r.mean_s : INFINITY;
  return r;
}

}  // namespace vigor::topic_tool
