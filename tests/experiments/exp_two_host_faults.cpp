// two_host_faults (issue 16): the eye-in-hand cell on two hosts (network namespaces, TwoHostCell)
// with faults on the link between them. Each run: the arm away from the target, ARM, and while
// the servo drives it, the fault; during the fault the operator (on the vision PC) sends STOP;
// then the fault ends, the arm must still be stopped, and CLEAR + ARM must converge. One JSON
// object per fault. What is measured on the control PC (vigor_cell_probe, the gateway's host):
//   stop_onset: the first STOPPING/FAULT status after the last valid screw (the bound is the
//     command deadline plus one controller cycle, 104 ms; for a stale screw the stop begins at
//     its arrival);
//   moved_on_stale: joint states commanding anything but a ramp down while the newest valid
//     screw was older than the deadline;
//   operator_stop: the STOP's arrival at the control PC after the vision PC wrote it;
//   rediscovery: the first screw at the control PC after the fault ended (or the restart).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <thread>

#include "experiment_environment.hpp"
#include "experiment_registry.hpp"
#include "fault_analysis.hpp"
#include "percentile.hpp"
#include "scenes.hpp"
#include "two_host_cell.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::experiments {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using test::Host;
using test::HostProbe;
constexpr int kDisarmed = 1, kArmed = 2, kMoving = 5;

struct Fault {
  std::string name;
  bool in_short = false;  // part of the short form CI runs
  // Starts the fault; returns when it is to be ended (the caller sends STOP meanwhile).
  std::function<void(test::TwoHostNetwork&, test::TwoHostCell&)> begin;
  std::chrono::milliseconds hold;
  std::function<void(test::TwoHostNetwork&, test::TwoHostCell&)> end;
  bool stops = true;  // the arm must stop (a small delay must not stop it)
};

std::vector<Fault> faults() {
  auto none = [](test::TwoHostNetwork&, test::TwoHostCell&) {};
  auto delay = [](double mean, double jitter, bool reorder) {
    return [=](test::TwoHostNetwork& n, test::TwoHostCell&) {
      test::LinkDelay d;
      d.mean_ms = mean;
      d.jitter_ms = jitter;
      d.reorder = reorder;
      n.set_delay(d);
    };
  };
  auto no_delay = [](test::TwoHostNetwork& n, test::TwoHostCell&) { n.set_delay({}); };
  return {
      {"loss_10pct", false, [](auto& n, auto&) { n.set_loss_one_in(10); }, 6000ms,
       [](auto& n, auto&) { n.set_loss_one_in(0); }, false},
      {"delay_5ms", false, delay(5, 2, false), 6000ms, no_delay, false},
      {"delay_50ms_reorder", false, delay(50, 20, true), 6000ms, no_delay, false},
      {"delay_150ms", true, delay(150, 0, false), 3000ms, no_delay, true},
      {"link_down_2s", true, [](auto& n, auto&) { n.set_link_up(false); }, 2000ms,
       [](auto& n, auto&) { n.set_link_up(true); }, true},
      {"link_down_30s", false, [](auto& n, auto&) { n.set_link_up(false); }, 30000ms,
       [](auto& n, auto&) { n.set_link_up(true); }, true},
      {"vision_pc_killed", false, [](auto&, auto& c) { c.kill(Host::kVision); }, 1000ms,
       [](auto&, auto& c) { c.start(Host::kVision); }, true},
      // robot_sim is a process of the control PC's launch, so it dies with it: there is no arm
      // left to stop (a real controller survives its PC: gateway_restarted shows what it does
      // when its client goes). What is measured is the recovery.
      {"control_pc_killed", false, [](auto&, auto& c) { c.kill(Host::kControl); }, 1000ms,
       [](auto&, auto& c) { c.start(Host::kControl); }, false},
      {"gateway_restarted", true,
       [](auto&, auto& c) { c.kill_process(Host::kControl, "robot_gateway"); }, 500ms, none, true},
  };
}

class Session {
 public:
  Session(test::TwoHostNetwork& net, test::TwoHostCell& cell)
      : net_(net),
        cell_(cell),
        vision_(cell.probe(Host::kVision)),
        control_(cell.probe(Host::kControl)) {}

  bool wait(const char* what, std::chrono::milliseconds timeout, const std::function<bool()>& f) {
    if (HostProbe::wait(f, timeout)) return true;
    spdlog::warn("two_host_faults: timed out waiting for {}", what);
    return false;
  }
  bool tracking() { return vision_.stat("edge_tracker", "tracking") == 1; }
  std::string move_to(const std::vector<double>& q) {
    std::string m = "move-to";
    for (int i = 0; i < 6; ++i) {
      m += ' ';  // (not " " + std::to_string(...): a false -Wrestrict of GCC 12)
      m += std::to_string(q[static_cast<std::size_t>(i)]);
    }
    return m;
  }
  bool move(const std::vector<double>& q) {
    vision_.send(move_to(q));
    return wait("move-to started", 10s, [&] { return control_.mode() == kMoving; }) &&
           wait("move-to finished", 90s, [&] { return control_.mode() == kDisarmed; }) &&
           wait("tracking after the move", 20s, [&] { return tracking(); });
  }
  // Brings the cell back to a known state: connected, disarmed, the tracker on the part.
  bool recover(const std::vector<double>& target) {
    if (!wait("the gateway", 60s, [&] { return control_.mode() >= 0; })) return false;
    if (control_.mode() != kDisarmed) {
      vision_.send("disarm");
      vision_.send("clear");
      if (!wait("DISARMED", 15s, [&] { return control_.mode() == kDisarmed; })) return false;
    }
    if (!wait("tracking", 15s, [&] { return tracking(); })) {
      spdlog::info("two_host_faults: tracker lost; the operator moves the arm to the target view");
      if (!move(target)) return false;
    }
    return true;
  }

  json run(const Fault& f, const std::vector<double>& target, const std::vector<double>& away,
           int index) {
    json r = {{"fault", f.name}};
    auto setup_failed = [&](const char* what) {
      // A stop before the fault (on this VM: the controller's watchdog when a real-time thread
      // waited too long) is not the fault's: the run is counted apart, with the gateway's reason.
      r["setup_failed"] = std::string(what) + " (gateway: " + control_.stop_reason() + ")";
      return r;
    };
    if (!recover(target)) return setup_failed("recovery");
    if (!move(away)) return setup_failed("the move away");
    vision_.send("arm");
    if (!wait("ARMED", 10s, [&] { return control_.mode() == kArmed; })) return setup_failed("ARM");
    std::this_thread::sleep_for(800ms);  // the servo drives the arm
    const int64_t t_fault = runtime::monotonic_ns();
    f.begin(net_, cell_);
    // The operator's STOP comes late in a long fault (the loop has run under it, or the fault
    // has stopped it by then), half-way through a short one.
    const auto stop_at = f.hold > 2000ms ? f.hold - 1000ms : f.hold / 2;
    std::this_thread::sleep_for(stop_at);
    const std::string stop_text = "fault test " + std::to_string(index);
    const int64_t t_op = vision_.sent_at("stop " + stop_text);
    std::this_thread::sleep_for(f.hold - stop_at);
    f.end(net_, cell_);
    const int64_t t_end = runtime::monotonic_ns();
    const auto back = [&] { return !control_.screws(t_end).empty(); };
    wait("screws at the gateway again", 60s, back);
    std::this_thread::sleep_for(2s);
    const int64_t t_rearm = runtime::monotonic_ns();
    const int mode_before_rearm = control_.mode();
    const auto joints = control_.joints(t_fault - 2'000'000'000);
    const auto screws = control_.screws(t_fault - 2'000'000'000);
    const test::StopAnalysis stop =
        test::analyse_stop(screws, joints, control_.events("status"), t_fault, t_rearm, {});
    bool converged_during = false;
    for (const auto& h : vision_.events("health", t_fault)) {
      if (h["t"].get<int64_t>() < t_op && h.value("name", "") == "pose_servo" &&
          h["stats"].value("converged", 0.0) == 1) {
        converged_during = true;
      }
    }
    r["converged_during_fault"] = converged_during;
    r["stopped"] = stop.stopped;
    r["stop_reason"] = stop.reason;
    r["stop_onset_ms"] = stop.onset_ms;
    if (f.name == "gateway_restarted") {
      // The gateway is gone: the controller stops by itself when its client is lost (or after
      // its watchdog's 5 cycles), which robot_sim reports on its log.
      const auto line = cell_.line_time(Host::kControl, "[warning] robot_sim: client", t_fault);
      r["stop_onset_ms"] = line ? static_cast<double>(*line - t_fault) * 1e-6 : -1.0;
      r["stopped"] = line.has_value();
    }
    r["moved_on_stale"] = stop.moved_on_stale;
    r["stayed_stopped"] = mode_before_rearm != kArmed || !f.stops;
    const auto last = control_.last_joints();
    r["at_rest_before_rearm"] = last && last->commanded == 0.0;
    double op_ms = -1;
    for (const auto& e : control_.events("op", t_op)) {
      if (e.value("text", "") == stop_text) {
        op_ms = static_cast<double>(e["t"].get<int64_t>() - t_op) * 1e-6;
        break;
      }
    }
    r["operator_stop_ms"] = op_ms;
    const auto rediscovery = test::seconds_to_first_screw(screws, t_end);
    r["rediscovery_s"] = rediscovery ? *rediscovery : -1.0;
    // The operator re-arms: CLEAR, then ARM, and the servo brings the camera home.
    bool converged = false;
    if (recover(target)) {
      const int64_t t_arm = runtime::monotonic_ns();
      vision_.send("arm");
      // A heartbeat of the servo's after the ARM says converged (not one from before it).
      const auto converged_since_arm = [&] {
        for (const auto& h : vision_.events("health", t_arm)) {
          if (h.value("name", "") == "pose_servo" && h["stats"].value("converged", 0.0) == 1) {
            return true;
          }
        }
        return false;
      };
      converged = wait("ARMED", 10s, [&] { return control_.mode() == kArmed; }) &&
                  wait("converged", 60s, converged_since_arm);
      vision_.send("disarm");
      wait("DISARMED", 10s, [&] { return control_.mode() == kDisarmed; });
    }
    r["converged_after_rearm"] = converged;
    vision_.forget();
    control_.forget();
    return r;
  }

 private:
  test::TwoHostNetwork& net_;
  test::TwoHostCell& cell_;
  HostProbe& vision_;
  HostProbe& control_;
};

json two_host_faults(const ExperimentOptions& options) {
  default_process_environment();
  if (!std::getenv("VIGOR_SOURCE_DIR")) ::setenv("VIGOR_SOURCE_DIR", source_path("").c_str(), 1);
  if (const std::string why = test::TwoHostNetwork::unavailable(); !why.empty()) {
    throw std::runtime_error("two_host_faults needs network namespaces: " + why);
  }
  const int runs = options.runs > 0 ? options.runs : 1;
  const bool short_form = options.parameter("short") != 0;
  test::TwoHostNetworkOptions no;
  no.prefix = "v16x" + std::to_string(::getpid() % 10000);
  no.subnet_octet = 10;
  no.delay_tool = test::bin("vigor_link_delay");
  test::TwoHostNetwork net(no);
  test::TwoHostCellOptions co;
  co.domain = test::domain_id();
  co.run_dir = std::filesystem::temp_directory_path() / (no.prefix + "_run");
  test::TwoHostCell cell(net, co);
  cell.start(Host::kControl);
  cell.start(Host::kVision);
  Session s(net, cell);
  HostProbe& vision = cell.probe(Host::kVision);
  HostProbe& control = cell.probe(Host::kControl);
  if (!s.wait("the tracker on the part", 90s, [&] { return s.tracking(); })) {
    throw std::runtime_error("the cell did not come up:\n" + cell.launcher_output(Host::kVision));
  }
  std::this_thread::sleep_for(2s);  // the tracker settles before the pose is taught
  vision.send("teach");
  if (!s.wait("the target", 20s, [&] { return vision.stat("pose_servo", "has_target") == 1; })) {
    throw std::runtime_error("TEACH failed");
  }
  const auto q = control.last_joints();
  if (!q) throw std::runtime_error("no joint state at the control PC");
  std::vector<double> target(q->q.begin(), q->q.begin() + 6), away = target;
  const double offset_deg[6] = {5, 4, -5, 6, 7, 9};
  for (int i = 0; i < 6; ++i) away[static_cast<std::size_t>(i)] += offset_deg[i] * M_PI / 180;

  json out = json::array();
  int index = 0;
  for (const Fault& f : faults()) {
    if (short_form && !f.in_short) continue;
    json summary = {{"experiment", "two_host_faults"}, {"fault", f.name}, {"runs", runs}};
    std::vector<double> onsets, op_ms, rediscovery;
    int stopped = 0, moved_on_stale = 0, stayed = 0, converged = 0, at_rest = 0,
        converged_during = 0;
    json setup_failures = json::array();
    int completed = 0;
    for (int attempts = 0; completed < runs && attempts < 2 * runs; ++attempts) {
      spdlog::info("two_host_faults: {} run {}/{}", f.name, completed + 1, runs);
      const json r = s.run(f, target, away, ++index);
      if (r.contains("setup_failed")) {
        spdlog::warn("two_host_faults: {} run {} could not be set up: {}; again", f.name,
                     completed + 1, r["setup_failed"].get<std::string>());
        setup_failures.push_back(r["setup_failed"]);
        continue;
      }
      ++completed;
      stopped += r["stopped"].get<bool>();
      if (r["stop_onset_ms"].get<double>() >= 0) onsets.push_back(r["stop_onset_ms"]);
      moved_on_stale += r["moved_on_stale"].get<int>();
      stayed += r["stayed_stopped"].get<bool>();
      at_rest += r["at_rest_before_rearm"].get<bool>();
      if (r["operator_stop_ms"].get<double>() >= 0) op_ms.push_back(r["operator_stop_ms"]);
      if (r["rediscovery_s"].get<double>() >= 0) rediscovery.push_back(r["rediscovery_s"]);
      converged += r["converged_after_rearm"].get<bool>();
      converged_during += r["converged_during_fault"].get<bool>();
      summary["last_stop_reason"] = r["stop_reason"];
    }
    summary["setup_failures"] = setup_failures;
    summary["runs_completed"] = completed;
    summary["stopped_runs"] = stopped;
    summary["must_stop"] = f.stops;
    summary["stop_onset_p50_ms"] = percentile(onsets, 0.5, -1);
    summary["stop_onset_max_ms"] = percentile(onsets, 1.0, -1);
    summary["moved_on_stale"] = moved_on_stale;
    summary["stayed_stopped_runs"] = stayed;
    summary["at_rest_before_rearm_runs"] = at_rest;
    summary["operator_stop_delivered"] = static_cast<int>(op_ms.size());
    summary["operator_stop_max_ms"] = percentile(op_ms, 1.0, -1);
    summary["rediscovery_max_s"] = percentile(rediscovery, 1.0, -1);
    summary["converged_after_rearm"] = completed == runs && converged == runs;
    summary["converged_during_fault_runs"] = converged_during;
    summary["parameters"] = options.parameters_json();
    out.push_back(summary);
  }
  return out;
}

const Registration registration{
    "two_host_faults",
    {"the eye-in-hand cell on two hosts (network namespaces, root): loss, delay, link cuts and "
     "crashes between them; per fault the stop onset, motion on stale commands, the operator "
     "STOP's latency, rediscovery and the re-armed convergence",
     two_host_faults,
     {{"short", {0, "1: only delay_150ms, link_down_2s and gateway_restarted (the CI form)"}}}}};

}  // namespace
}  // namespace vigor::experiments
