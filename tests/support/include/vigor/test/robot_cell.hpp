#pragma once
// The robot side of the cell for the safety tests and the stop-latency experiment, every part in
// its own process: robot_sim (the VME side, TCP server, cycle log), optionally a TCP relay the test
// owns between it and the gateway, robot_gateway (DDS + TCP) and, when asked, pose_servo. The test
// itself is one more DDS participant: it publishes screws, poses and operator commands and reads
// RobotStatus.
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "vigor/runtime/process.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/cycle_log.hpp"
#include "vigor/test/tcp_relay.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::test {

using namespace std::chrono_literals;
using runtime::ChildProcess;
using runtime::ProcessSpec;
using runtime::QosKind;

// A process whose output is kept (shown when a test fails) and searched.
class Logged {
 public:
  Logged(const std::string& label, std::vector<std::string> argv, int realtime_priority = 0)
      : label_(label) {
    ProcessSpec spec;
    spec.argv = std::move(argv);
    spec.on_line = [this](const std::string& line) {
      std::lock_guard lock(mutex_);
      text_ += line + "\n";
    };
    spec.realtime_priority = realtime_priority;
    process_ = std::make_unique<ChildProcess>(std::move(spec));
  }
  std::string text() const {
    std::lock_guard lock(mutex_);
    return "--- " + label_ + " ---\n" + text_;
  }
  std::optional<std::string> find(const std::regex& pattern, int group = 1) const {
    std::lock_guard lock(mutex_);
    std::smatch m;
    if (!std::regex_search(text_, m, pattern)) return std::nullopt;
    return m[group].str();
  }
  ChildProcess& process() { return *process_; }

 private:
  std::string label_;
  mutable std::mutex mutex_;
  std::string text_;
  std::unique_ptr<ChildProcess> process_;
};

// Calls `fn` every `period` on its own thread until stop() or destruction (so a failed
// assertion that returns early cannot leave a joinable thread behind).
class Repeating {
 public:
  Repeating(std::chrono::milliseconds period, std::function<void()> fn)
      : thread_([this, period, fn = std::move(fn)] {
          while (!stop_) {
            fn();
            std::this_thread::sleep_for(period);
          }
        }) {}
  ~Repeating() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

struct CellOptions {
  std::vector<std::string> sim_sets;      // robot_sim --set overrides
  std::vector<std::string> gateway_sets;  // robot_gateway --set overrides
  std::string initial_joints;             // robot_sim --initial-joints, empty: ready pose
  bool relay = false;                     // a TcpRelay between gateway and controller
  // As deploy/cell-eye-in-hand.yaml: robot_sim runs SCHED_FIFO at this priority, and so does
  // the gateway's controller link thread (0: normal scheduling).
  int realtime_priority = 50;
};

class RobotCell {
 public:
  explicit RobotCell(const CellOptions& o)
      : dir_(std::filesystem::temp_directory_path() /
             ("vigor_safety_" + std::to_string(::getpid()) + "_" + std::to_string(++serial()))),
        participant_(
            runtime::ParticipantOptions{"robot_cell_client", domain_id(), "", "vigor_participant"}),
        // The offered deadline must not exceed the gateway's requested one (screw.deadline_ms),
        // or the two do not match.
        screw_pub_(participant_, "robot/cmd_screw", QosKind::kCommand, 50ms),
        command_pub_(participant_, "operator/command", QosKind::kEvent),
        pose_pub_(participant_, "tracker/pose", QosKind::kState),
        status_sub_(participant_, "robot/status", QosKind::kLatched,
                    [this](const msg::RobotStatus& m, const runtime::SampleMeta&) {
                      std::lock_guard lock(mutex_);
                      status_ = m;
                    }),
        health_sub_(participant_, "health", QosKind::kLatched,
                    [this](const msg::Health& m, const runtime::SampleMeta&) {
                      std::lock_guard lock(mutex_);
                      for (const auto& kv : m.stats()) {
                        stats_[m.name().to_string() + "/" + kv.key().to_string()] = kv.value();
                      }
                    }),
        joint_sub_(participant_, "robot/joint_state", QosKind::kState,
                   [this](const msg::JointState& m, const runtime::SampleMeta&) {
                     double fastest = 0;
                     for (double v : m.velocity()) fastest = std::max(fastest, std::abs(v));
                     std::lock_guard lock(mutex_);
                     joint_speed_ = fastest;
                     joint_stamp_ = m.header().stamp_ns();
                   }),
        screw_sub_(participant_, "robot/cmd_screw", QosKind::kCommand,
                   [this](const msg::VelocityScrew& m, const runtime::SampleMeta&) {
                     std::lock_guard lock(mutex_);
                     screws_.push_back({runtime::monotonic_ns(), m});
                   }) {
    std::filesystem::create_directories(dir_);
    std::vector<std::string> sim = {bin("robot_sim"), "--set", "link.port=0", "--set",
                                    "log.csv=" + cycle_log_path()};
    for (const auto& s : o.sim_sets) sim.insert(sim.end(), {"--set", s});
    if (!o.initial_joints.empty()) sim.insert(sim.end(), {"--initial-joints", o.initial_joints});
    sim_ = std::make_unique<Logged>("robot_sim", sim, o.realtime_priority);
    const std::regex listening("listening on 127\\.0\\.0\\.1:([0-9]+)");
    if (!eventually([&] { return sim_->find(listening).has_value(); }, 10s)) {
      throw std::runtime_error("robot_sim did not start\n" + sim_->text());
    }
    controller_port_ = static_cast<uint16_t>(std::stoi(*sim_->find(listening)));
    uint16_t gateway_port = controller_port_;
    if (o.relay) {
      relay_ = std::make_unique<testing::TcpRelay>(controller_port_);
      gateway_port = relay_->port();
    }
    std::vector<std::string> gw = {bin("robot_gateway"),
                                   "--domain",
                                   std::to_string(domain_id()),
                                   "--set",
                                   "controller.port=" + std::to_string(gateway_port),
                                   "--set",
                                   "controller.backoff_initial_ms=20",
                                   "--set",
                                   "controller.backoff_max_ms=200"};
    for (const auto& s : o.gateway_sets) gw.insert(gw.end(), {"--set", s});
    gw.insert(gw.end(), {"--set", "controller.realtime_priority=" + std::to_string(o.realtime_priority)});
    gateway_ = std::make_unique<Logged>("robot_gateway", gw);
    if (!eventually(
            [&] {
              auto s = status();
              return s && s->controller_connected() && s->mode() == msg::ROBOT_DISARMED;
            },
            20s)) {
      throw std::runtime_error("the gateway did not connect\n" + logs());
    }
    // Our own screw reader matches our writer too: wait for two.
    if (!eventually([&] { return command_pub_.matched() > 0 && screw_pub_.matched() > 1; }, 10s)) {
      throw std::runtime_error("the gateway does not listen\n" + logs());
    }
  }
  ~RobotCell() {
    servo_.reset();
    gateway_.reset();
    sim_.reset();
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  // pose_servo in its own process, teaching from the poses this test publishes.
  void start_servo(const std::vector<std::string>& sets) {
    std::vector<std::string> argv = {bin("pose_servo"), "--domain", std::to_string(domain_id()),
                                     "--set", "target_file=" + (dir_ / "target.yaml").string()};
    for (const auto& s : sets) argv.insert(argv.end(), {"--set", s});
    servo_ = std::make_unique<Logged>("pose_servo", argv);
  }
  Logged& servo() { return *servo_; }

  void command(msg::OperatorAction action, const std::string& target,
               std::vector<double> values = {}) {
    msg::OperatorCommand c;
    c.header().stamp_ns(runtime::now_ns());
    c.header().seq(++command_seq_);
    c.action(action);
    c.target(target);
    c.values(values);
    c.issuer("safety test");
    command_pub_.publish(c);
  }
  void arm() {
    command(msg::OP_ARM, "robot_gateway");
    if (!eventually([&] { return mode() == msg::ROBOT_ARMED; }, 5s)) {
      throw std::runtime_error("the gateway did not arm\n" + logs());
    }
  }

  // Echoes the newest joint state heard, as the servos do (the gateway's round trip), unless
  // `echo` names another stamp.
  void publish_screw(const std::array<double, 6>& twist, const std::string& frame = "camera",
                     std::optional<int64_t> echo = std::nullopt) {
    msg::VelocityScrew s;
    s.joint_state_stamp_ns(echo ? *echo : newest_joint_stamp());
    s.header().stamp_ns(runtime::now_ns());
    s.header().frame_id(frame);
    s.header().seq(++screw_seq_);
    s.linear({twist[0], twist[1], twist[2]});
    s.angular({twist[3], twist[4], twist[5]});
    screw_pub_.publish(s);
  }

  int64_t newest_joint_stamp() {
    std::lock_guard lock(mutex_);
    return joint_stamp_;
  }

  std::optional<msg::RobotStatus> status() {
    std::lock_guard lock(mutex_);
    return status_;
  }
  msg::RobotMode mode() {
    auto s = status();
    return s ? s->mode() : msg::ROBOT_DISCONNECTED;
  }
  std::string stop_reason() {
    auto s = status();
    return s ? s->stop_reason().to_string() : std::string();
  }

  // A component's latest Health stat ("robot_gateway", "screw_gap_max_ms").
  std::optional<double> health_stat(const std::string& component, const std::string& key) {
    std::lock_guard lock(mutex_);
    auto it = stats_.find(component + "/" + key);
    if (it == stats_.end()) return std::nullopt;
    return it->second;
  }

  // The largest joint speed in the gateway's latest JointState, rad/s.
  double joint_speed() {
    std::lock_guard lock(mutex_);
    return joint_speed_;
  }

  struct ReceivedScrew {
    int64_t rx_ns;
    msg::VelocityScrew screw;
  };
  std::vector<ReceivedScrew> screws() {
    std::lock_guard lock(mutex_);
    return screws_;
  }

  runtime::Publisher<msg::TrackedPose>& pose_publisher() { return pose_pub_; }
  runtime::Participant& participant() { return participant_; }
  testing::TcpRelay& relay() { return *relay_; }

  // Stops robot_sim (SIGTERM: its log is flushed) and reads every cycle it ran.
  std::vector<CycleRow> stop_and_read_cycles() {
    gateway_.reset();
    const auto status = sim_->process().stop();
    if (!status.success()) throw std::runtime_error("robot_sim: " + status.describe());
    return read_cycle_log(cycle_log_path());
  }

  // Stops robot_sim alone (SIGTERM) while the gateway still answers, so that its last line
  // ("stopped after N cycles (... missed cycles)") counts only the cycles missed while both ran.
  std::string stop_controller() {
    const auto status = sim_->process().stop();
    if (!status.success()) throw std::runtime_error("robot_sim: " + status.describe());
    return sim_->text();
  }

  std::string logs() const {
    return (sim_ ? sim_->text() : "") + (gateway_ ? gateway_->text() : "") +
           (servo_ ? servo_->text() : "");
  }

 private:
  static int& serial() {
    static int n = 0;
    return n;
  }
  std::string cycle_log_path() const { return (dir_ / "cycles.csv").string(); }

  std::filesystem::path dir_;
  runtime::Participant participant_;
  runtime::Publisher<msg::VelocityScrew> screw_pub_;
  runtime::Publisher<msg::OperatorCommand> command_pub_;
  runtime::Publisher<msg::TrackedPose> pose_pub_;
  std::mutex mutex_;
  std::optional<msg::RobotStatus> status_;
  std::vector<ReceivedScrew> screws_;
  runtime::Subscriber<msg::RobotStatus> status_sub_;
  double joint_speed_ = 0;
  int64_t joint_stamp_ = 0;
  std::map<std::string, double> stats_;
  runtime::Subscriber<msg::Health> health_sub_;
  runtime::Subscriber<msg::JointState> joint_sub_;
  runtime::Subscriber<msg::VelocityScrew> screw_sub_;
  std::unique_ptr<Logged> sim_, gateway_, servo_;
  std::unique_ptr<testing::TcpRelay> relay_;
  uint16_t controller_port_ = 0;
  uint64_t command_seq_ = 0, screw_seq_ = 0;
};

}  // namespace vigor::test
