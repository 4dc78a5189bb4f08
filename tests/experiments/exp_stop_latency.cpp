// stop_latency (issue 4): the command stream to an arm moving at the servo's speed limit stops,
// either because the servo process is killed (the gateway's command deadline must act) or
// because the controller link is cut silently (robot_sim's watchdog must act). Real processes:
// robot_sim, a TCP relay owned here, robot_gateway and pose_servo; this program publishes the
// tracked poses and kills or cuts. Every time is read off robot_sim's own cycle log.
//   onset: last command to the first cycle that decelerates (goal: deadline + one cycle)
//   rest:  onset to every joint at rest (bound: speed / the configured deceleration)
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <regex>

#include "experiment_environment.hpp"
#include "experiment_registry.hpp"
#include "percentile.hpp"
#include "vigor/msg_convert/convert.hpp"
#include "vigor/test/robot_cell.hpp"

namespace vigor::experiments {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

constexpr double kCycleMs = 4.0;             // robot_sim's default cycle
constexpr double kDeadlineMs = 100.0;        // the gateway's default command deadline
constexpr int kWatchdogCycles = 5;           // robot_sim's default
constexpr double kGatewayStopDecel = 6.0;    // rad/s^2, slowest of limits.stop_deceleration
constexpr double kWatchdogStopDecel = 10.0;  // rad/s^2, slowest of watchdog.stop_deceleration

msg::TrackedPose tracked(double x, uint64_t seq) {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.linear() = Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY()).toRotationMatrix();
  e.translation() = Eigen::Vector3d(x, 0, 0.35);
  msg::TrackedPose m;
  m.header().stamp_ns(runtime::now_ns());
  m.header().frame_id("camera");
  m.header().seq(seq);
  m.image_seq(seq);
  msg_convert::set_pose(m, e);
  m.status(msg::TRACKING_OK);
  m.quality(0.9);
  return m;
}

struct Event {
  int64_t last_command_ns = 0;          // the last screw seen before the kill, or the cut
  int64_t gateway_last_command_ns = 0;  // the last screw the gateway received (0: unknown)
  int64_t event_ns = 0;
  int64_t window_end_ns = 0;  // before the next run re-arms
};

json summarise(const std::string& cause, const std::vector<Event>& events,
               const std::vector<test::CycleRow>& rows, double goal_ms, double decel) {
  std::vector<double> onset, gateway_onset, rest, speed;
  std::vector<std::string> not_measured;
  double worst_rest_excess_ms = -1e9;  // rest minus what the deceleration allows, worst run
  for (const auto& e : events) {
    const auto t = test::stop_timing(rows, e.event_ns, e.window_end_ns);
    if (!t.onset_ns || !t.rest_ns || t.speed_before < 0.01) {
      not_measured.push_back(t.speed_before < 0.01 ? "not moving at the event"
                             : !t.onset_ns         ? "no deceleration"
                                                   : "not at rest");
      continue;
    }
    onset.push_back((*t.onset_ns - e.last_command_ns) / 1e6);
    if (e.gateway_last_command_ns > 0) {
      gateway_onset.push_back((*t.onset_ns - e.gateway_last_command_ns) / 1e6);
    }
    rest.push_back((*t.rest_ns - *t.onset_ns) / 1e6);
    // From the onset cycle the speed falls by decel * cycle per cycle: speed / decel, rounded
    // up to whole cycles, plus the onset cycle itself.
    const double allowed = kCycleMs * (std::ceil(1e3 * t.speed_before / decel / kCycleMs) + 1);
    worst_rest_excess_ms = std::max(worst_rest_excess_ms, rest.back() - allowed);
    speed.push_back(t.speed_before);
  }
  return {
      {"experiment", "stop_latency"},
      {"cause", cause},
      {"runs", events.size()},
      {"runs_not_measured", not_measured},
      {"cycle_ms", kCycleMs},
      {"goal_onset_ms", goal_ms},
      {"onset_p50_ms", percentile(onset, 0.5)},
      {"onset_max_ms", onset.empty() ? 0 : *std::max_element(onset.begin(), onset.end())},
      {"rest_max_ms", rest.empty() ? 0 : *std::max_element(rest.begin(), rest.end())},
      {"stop_deceleration_rad_s2", decel},
      {"rest_minus_allowed_max_ms", rest.empty() ? 0 : worst_rest_excess_ms},
      {"speed_rad_s", percentile(speed, 0.5)},
      {"onset_ms", onset},
      // From the last screw the gateway itself received (its Health's last_screw_rx_ns):
      // without the delivery delay to this program or to the gateway.
      {"gateway_onset_p50_ms", percentile(gateway_onset, 0.5)},
      {"gateway_onset_max_ms",
       gateway_onset.empty() ? 0 : *std::max_element(gateway_onset.begin(), gateway_onset.end())},
      {"gateway_onset_ms", gateway_onset}};
}

json stop_latency(const ExperimentOptions& options) {
  default_process_environment();
  const int runs = options.runs > 0 ? options.runs : 10;
  const int realtime_priority = static_cast<int>(options.parameter("realtime_priority"));
  test::RobotCell cell(
      {{},
       {"screw.deadline_ms=" + std::to_string(kDeadlineMs), "controller.state_timeout_ms=100"},
       "",
       true,
       realtime_priority});
  // The cell's servo limits (deploy/cell-eye-in-hand.yaml).
  const std::vector<std::string> servo_sets = {"max_linear_m_s=0.05", "max_angular_rad_s=0.15",
                                               "pose_timeout_ms=10000"};
  std::atomic<uint64_t> seq{0};
  std::atomic<double> offset{0.0};
  test::Repeating poses(40ms, [&] { cell.pose_publisher().publish(tracked(offset, ++seq)); });
  auto start_servo = [&](const std::string& expect) {
    const int64_t started_ns = runtime::monotonic_ns();
    cell.start_servo(servo_sets);
    if (!test::eventually(
            [&] { return cell.servo().find(std::regex("(" + expect + ")")).has_value(); }, 10s)) {
      throw std::runtime_error("pose_servo did not start\n" + cell.logs());
    }
    // Its screws reach us (and so the gateway, matched the same way) before anything is armed.
    if (!test::eventually(
            [&] {
              const auto screws = cell.screws();
              return !screws.empty() && screws.back().rx_ns > started_ns;
            },
            10s)) {
      throw std::runtime_error("no screws from the new pose_servo\n" + cell.logs());
    }
  };
  start_servo("starting:");
  if (!test::eventually([&] { return cell.pose_publisher().matched() > 0; }, 10s)) {
    throw std::runtime_error("pose_servo does not listen to tracker/pose\n" + cell.logs());
  }
  std::this_thread::sleep_for(1000ms);  // pose_servo teaches from >= 10 poses (25 at 40 ms)
  cell.command(msg::OP_TEACH, "pose_servo");
  if (!test::eventually(
          [&] { return cell.servo().find(std::regex("(target taught)")).has_value(); }, 5s)) {
    throw std::runtime_error("TEACH failed\n" + cell.logs());
  }
  auto arm = [&](int run) {
    offset = (run % 2 == 0) ? 0.03 : -0.03;  // back and forth, so the arm stays in its workspace
    cell.command(msg::OP_CLEAR, "robot_gateway");
    // A clear also re-arms a controller whose watchdog fired (a fresh stream of zero commands).
    test::eventually(
        [&] {
          auto s = cell.status();
          return s && s->controller_connected() && s->fault_code() == 0 &&
                 s->mode() == msg::ROBOT_DISARMED;
        },
        3s);
    std::this_thread::sleep_for(100ms);
    cell.arm();
    std::this_thread::sleep_for(800ms);  // at the servo's speed limit
    if (!test::eventually([&] { return cell.joint_speed() > 0.01; }, 2s)) {
      const auto screws = cell.screws();
      const auto& last = screws.back().screw;
      spdlog::warn("run {}: armed, but the arm does not move (mode {}, last screw [{} {} {}])", run,
                   static_cast<int>(cell.mode()), last.linear()[0], last.linear()[1],
                   last.linear()[2]);
    }
  };
  std::vector<Event> killed, cut;
  for (int run = 0; run < runs; ++run) {
    spdlog::info("stop_latency: servo kill {}/{}", run + 1, runs);
    if (run > 0) start_servo("target loaded");
    std::this_thread::sleep_for(300ms);
    arm(run);
    Event e;
    e.event_ns = runtime::monotonic_ns();
    cell.servo().process().send_signal(SIGKILL);
    cell.servo().process().wait_for(2s);
    for (const auto& s : cell.screws()) {
      if (s.rx_ns <= e.event_ns) e.last_command_ns = std::max(e.last_command_ns, s.rx_ns);
    }
    if (!test::eventually([&] { return cell.mode() == msg::ROBOT_FAULT; }, 3s)) {
      throw std::runtime_error("the gateway did not stop after the servo was killed\n" +
                               cell.logs());
    }
    std::this_thread::sleep_for(300ms);
    e.window_end_ns = runtime::monotonic_ns();
    // The gateway reports its last screw's arrival once a second: read it from a Health sent
    // after the kill (no screw arrives until the next run's servo starts).
    std::this_thread::sleep_for(1000ms);
    if (const auto rx = cell.health_stat("robot_gateway", "last_screw_rx_ns");
        rx && *rx <= static_cast<double>(e.event_ns)) {
      e.gateway_last_command_ns = static_cast<int64_t>(*rx);
    }
    killed.push_back(e);
  }
  start_servo("target loaded");
  std::this_thread::sleep_for(300ms);
  for (int run = 0; run < runs; ++run) {
    spdlog::info("stop_latency: link cut {}/{}", run + 1, runs);
    arm(run);
    Event e;
    e.event_ns = runtime::monotonic_ns();
    e.last_command_ns = e.event_ns;  // nothing crosses the relay from here on
    cell.relay().pause();
    if (!test::eventually(
            [&] {
              auto s = cell.status();
              return s && !s->controller_connected();
            },
            5s)) {
      throw std::runtime_error("the gateway did not notice the cut\n" + cell.logs());
    }
    std::this_thread::sleep_for(300ms);
    cell.relay().resume();
    if (!test::eventually(
            [&] {
              auto s = cell.status();
              return s && s->controller_connected();
            },
            10s)) {
      throw std::runtime_error("the gateway did not reconnect\n" + cell.logs());
    }
    std::this_thread::sleep_for(300ms);
    e.window_end_ns = runtime::monotonic_ns();
    cut.push_back(e);
  }
  poses.stop();
  if (std::getenv("VIGOR_EXPERIMENT_LOGS")) std::fputs(cell.logs().c_str(), stderr);
  const auto rows = cell.stop_and_read_cycles();
  json result = json::array(
      {summarise("servo_killed", killed, rows, kDeadlineMs + kCycleMs, kGatewayStopDecel),
       summarise("link_cut", cut, rows, kWatchdogCycles * kCycleMs + kCycleMs,
                 kWatchdogStopDecel)});
  for (auto& line : result) line["parameters"] = options.parameters_json();
  return result;
}

const Registration registration{
    "stop_latency",
    {"servo killed / controller link cut while the arm moves at the servo's limit (processes)",
     stop_latency,
     {{"realtime_priority",
       {50,
        "SCHED_FIFO priority of robot_sim and the gateway's controller link thread (0: normal), as "
        "the cell"}}}}};

}  // namespace
}  // namespace vigor::experiments
