#include "fault_analysis.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <utility>

namespace vigor::test {

namespace {
constexpr int kStopping = 3, kFault = 6;
}

std::vector<ScrewSample> valid_screws(const std::vector<ScrewSample>& screws,
                                      const std::vector<JointSample>& joints,
                                      const GatewayRules& rules) {
  // Joint stamp -> arrival here, sorted by stamp. The probe's reader may miss a state of the
  // 250 Hz stream; one it missed arrived as its neighbours did, shifted by the difference of
  // the stamps (both on the control PC's clocks).
  std::vector<std::pair<int64_t, int64_t>> heard;
  heard.reserve(joints.size());
  for (const auto& j : joints) heard.emplace_back(j.stamp, j.t);
  std::sort(heard.begin(), heard.end());
  auto arrival_of = [&](int64_t stamp) -> std::optional<int64_t> {
    if (heard.empty()) return std::nullopt;
    auto it = std::lower_bound(heard.begin(), heard.end(), std::make_pair(stamp, INT64_MIN));
    if (it != heard.end() && it->first == stamp) return it->second;
    // The nearest state heard, within 20 ms of the echoed one.
    const auto* best = it != heard.end() ? &*it : nullptr;
    if (it != heard.begin()) {
      const auto& before = *std::prev(it);
      if (!best || stamp - before.first < best->first - stamp) best = &before;
    }
    if (!best || std::abs(best->first - stamp) > 20'000'000) return std::nullopt;
    return best->second + (stamp - best->first);
  };
  std::vector<ScrewSample> out;
  for (const auto& s : screws) {
    const auto published = arrival_of(s.echo);
    if (published && static_cast<double>(s.t - *published) * 1e-6 <= rules.max_round_trip_ms) {
      out.push_back(s);
    }
  }
  return out;
}

StopAnalysis analyse_stop(const std::vector<ScrewSample>& screws,
                          const std::vector<JointSample>& joints,
                          const std::vector<nlohmann::json>& statuses, int64_t from, int64_t to,
                          const GatewayRules& rules) {
  StopAnalysis a;
  for (const auto& s : statuses) {
    const int64_t t = s.value("t", int64_t{0});
    const int mode = s.value("mode", -1);
    // A DISARM ramps down too, without a reason: not a stop; the operator's STOP is measured
    // on its own (its latency), not as the fault's.
    const std::string reason = s.value("reason", "");
    const bool stop = (mode == kFault || (mode == kStopping && !reason.empty())) &&
                      reason.rfind("operator stop", 0) != 0;
    if (t >= from && t < to && stop) {
      a.stopped = true;
      a.stop_t = t;
      a.reason = s.value("reason", "");
      break;
    }
  }
  const auto valid = valid_screws(screws, joints, rules);
  auto newest_valid_before = [&](int64_t t) -> std::optional<int64_t> {
    const auto it = std::upper_bound(valid.begin(), valid.end(), t,
                                     [](int64_t x, const ScrewSample& s) { return x < s.t; });
    if (it == valid.begin()) return std::nullopt;
    return std::prev(it)->t;
  };
  if (a.stopped) {
    if (const auto last = newest_valid_before(a.stop_t)) {
      a.onset_ms = static_cast<double>(a.stop_t - *last) * 1e-6;
    }
  }
  // The joint state of a cycle reaches the probe a little after the gateway decided it: one
  // cycle of slack beyond the bound.
  const double stale_after_ms = rules.deadline_ms + 2 * rules.cycle_ms;
  const JointSample* previous = nullptr;
  for (const auto& j : joints) {
    if (j.t < from || j.t >= to) {
      previous = nullptr;
      continue;
    }
    const auto last = newest_valid_before(j.t);
    const bool stale = !last || static_cast<double>(j.t - *last) * 1e-6 > stale_after_ms;
    const bool ramping_down = previous && j.commanded < previous->commanded;
    if (stale && j.commanded > 0 && !ramping_down) ++a.moved_on_stale;
    previous = &j;
  }
  return a;
}

std::optional<double> seconds_to_first_screw(const std::vector<ScrewSample>& screws, int64_t from) {
  for (const auto& s : screws) {
    if (s.t >= from) return static_cast<double>(s.t - from) * 1e-9;
  }
  return std::nullopt;
}

}  // namespace vigor::test
