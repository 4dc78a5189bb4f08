#pragma once
// What the control PC's probe saw during a fault, judged against the gateway's rules: when the
// stop began after the last valid screw, whether the arm moved on a stale command, when screws
// came back. Pure functions of the probe's samples (host_probe.hpp), all on one monotonic clock.
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "host_probe.hpp"

namespace vigor::test {

struct GatewayRules {
  double deadline_ms = 100;        // screw.deadline_ms
  double cycle_ms = 4;             // the controller's cycle
  double max_round_trip_ms = 200;  // screw.max_round_trip_ms
};

struct StopAnalysis {
  bool stopped = false;
  int64_t stop_t = 0;  // the first STOPPING or FAULT status after the fault began
                       // with a reason other than the operator's STOP
  std::string reason;
  double onset_ms = -1;    // stop_t minus the arrival of the last valid screw before it
  int moved_on_stale = 0;  // joint states commanding motion that is not a ramp down while
                           // the newest valid screw was older than deadline + a cycle
};

// A screw is valid when the joint state it echoes reached the probe at most max_round_trip_ms
// before the screw did (the gateway's own test, on the probe's host); a state the probe's
// reader missed is placed by the nearest one it heard (within 20 ms of stamps).
std::vector<ScrewSample> valid_screws(const std::vector<ScrewSample>& screws,
                                      const std::vector<JointSample>& joints,
                                      const GatewayRules& rules);

// Over [from, to): `statuses` are the probe's "status" events.
StopAnalysis analyse_stop(const std::vector<ScrewSample>& screws,
                          const std::vector<JointSample>& joints,
                          const std::vector<nlohmann::json>& statuses, int64_t from, int64_t to,
                          const GatewayRules& rules);

// Seconds from `from` to the first screw at or after it; nullopt if none came.
std::optional<double> seconds_to_first_screw(const std::vector<ScrewSample>& screws, int64_t from);

}  // namespace vigor::test
