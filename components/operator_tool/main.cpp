// `vigor op`: the operator's command line. Sends OperatorCommand samples and reads the cell's
// status (RobotStatus, JointState, every component's Health).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "vigor/operator_tool/stored_positions.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/robot_mode.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"

using namespace vigor;
using runtime::QosKind;

namespace {

const char* severity_name(msg::Severity s) {
  switch (s) {
    case msg::HEALTH_OK:
      return "ok";
    case msg::HEALTH_WARNING:
      return "warning";
    case msg::HEALTH_CRITICAL:
      return "critical";
    case msg::HEALTH_FAILED:
      return "failed";
  }
  return "?";
}

// Everything the cell says about itself, kept up to date by subscriptions.
class CellView {
 public:
  explicit CellView(runtime::Participant& p)
      : status_(p, "robot/status", QosKind::kLatched,
                [this](const msg::RobotStatus& m, const runtime::SampleMeta&) {
                  std::lock_guard lock(mutex_);
                  robot_ = m;
                }),
        joints_(p, "robot/joint_state", QosKind::kState,
                [this](const msg::JointState& m, const runtime::SampleMeta&) {
                  std::lock_guard lock(mutex_);
                  joints_msg_ = m;
                }),
        health_(p, "health", QosKind::kLatched,
                [this](const msg::Health& m, const runtime::SampleMeta&) {
                  std::lock_guard lock(mutex_);
                  components_[m.name().to_string()] = m;
                }) {}

  std::string describe() {
    std::lock_guard lock(mutex_);
    std::ostringstream out;
    out << std::fixed << std::setprecision(4);
    if (robot_) {
      out << "robot: " << runtime::robot_mode_name(robot_->mode())
          << (robot_->controller_connected() ? "" : " (controller not connected)");
      if (robot_->stop_reason().size() > 0)
        out << "  stop reason: " << robot_->stop_reason().to_string();
      out << "  limits: 0x" << std::hex << robot_->active_limits() << std::dec
          << "  condition: " << robot_->jacobian_condition() << "\n";
    } else {
      out << "robot: no status received\n";
    }
    if (joints_msg_) {
      out << "joints (rad):";
      for (double q : joints_msg_->position()) out << " " << q;
      out << "\n";
    }
    for (const auto& [name, h] : components_) {
      out << "  " << std::left << std::setw(16) << name << std::setw(9)
          << severity_name(h.severity()) << h.message().to_string();
      for (const auto& kv : h.stats()) out << "  " << kv.key().to_string() << "=" << kv.value();
      out << "\n";
    }
    return out.str();
  }

  std::optional<double> stat(const std::string& component, const std::string& key) {
    std::lock_guard lock(mutex_);
    auto it = components_.find(component);
    if (it == components_.end()) return std::nullopt;
    for (const auto& kv : it->second.stats()) {
      if (kv.key().to_string() == key) return kv.value();
    }
    return std::nullopt;
  }
  std::optional<msg::RobotStatus> robot() {
    std::lock_guard lock(mutex_);
    return robot_;
  }
  std::optional<msg::JointState> joints() {
    std::lock_guard lock(mutex_);
    return joints_msg_;
  }

 private:
  std::mutex mutex_;
  std::optional<msg::RobotStatus> robot_;
  std::optional<msg::JointState> joints_msg_;
  std::map<std::string, msg::Health> components_;
  runtime::Subscriber<msg::RobotStatus> status_;
  runtime::Subscriber<msg::JointState> joints_;
  runtime::Subscriber<msg::Health> health_;
};

struct Options {
  int domain = -1;
  std::string profiles;
  std::string target;
  std::vector<double> values;
  std::string text;
  double duration_s = 1.0;
  double rate_hz = 20.0;
  double timeout_s = 60.0;
  std::string component = "pose_servo";
  std::string stat = "converged";
  double threshold = 1.0;
  bool once = false;
  bool wait_arrival = false;
  std::vector<std::string> move_target;  // a stored position's name, or 6 joint angles
  std::string position_name;
  std::string positions_file = operator_tool::default_positions_file();
};

// `move-to` takes a stored position's name or six joint angles.
std::vector<double> resolve_move_target(const Options& o) {
  if (o.move_target.size() == 1) {
    const auto q = operator_tool::StoredPositions::load(o.positions_file).get(o.move_target[0]);
    return {q.begin(), q.end()};
  }
  if (o.move_target.size() != 6) {
    throw std::runtime_error("move-to: give a stored position's name or 6 joint angles (rad)");
  }
  std::vector<double> q;
  for (const auto& text : o.move_target) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != text.size() || !std::isfinite(v)) {
      throw std::runtime_error("move-to: '" + text + "' is not a finite joint angle (rad)");
    }
    q.push_back(v);
  }
  return q;
}

int store_position(runtime::Participant& p, const Options& o) {
  CellView view(p);
  std::optional<msg::JointState> js;
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!(js = view.joints()) && std::chrono::steady_clock::now() < until) {
    if (runtime::StopSignal::wait_for(std::chrono::milliseconds(20))) return 1;
  }
  if (!js || js->position().size() < 6) {
    spdlog::error("no robot/joint_state received on domain {} (is the gateway running?)",
                  p.domain_id());
    return 1;
  }
  auto positions = operator_tool::StoredPositions::load(o.positions_file);
  operator_tool::JointPosition q{};
  for (size_t i = 0; i < 6; ++i) q[i] = js->position()[i];
  positions.set(o.position_name, q);
  positions.save(o.positions_file);
  std::cout << "stored '" << o.position_name << "' in " << o.positions_file << ":";
  for (double v : q) std::cout << " " << v;
  std::cout << "\n";
  return 0;
}

// After a MOVE_TO: the gateway's mode goes MOVING and back to DISARMED on arrival; any other
// end (a latched stop, a refusal that never starts the move) is a failure, with its reason.
int wait_for_move(CellView& view, double timeout_s) {
  const auto start = std::chrono::steady_clock::now();
  const auto until = start + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::duration<double>(timeout_s));
  bool moving = false;
  while (std::chrono::steady_clock::now() < until) {
    const auto robot = view.robot();
    if (robot) {
      if (robot->mode() == msg::ROBOT_MOVING) moving = true;
      if (moving && robot->mode() == msg::ROBOT_DISARMED) return 0;
      if (robot->mode() == msg::ROBOT_FAULT) {
        spdlog::error("the move stopped: {}", robot->stop_reason().to_string());
        return 1;
      }
      if (!moving && std::chrono::steady_clock::now() - start > std::chrono::seconds(3)) {
        spdlog::error("the move did not start (robot {}: see robot_gateway's log)",
                      runtime::robot_mode_name(robot->mode()));
        return 1;
      }
    }
    if (runtime::StopSignal::wait_for(std::chrono::milliseconds(20))) return 1;
  }
  spdlog::error("timeout: the move did not end within {} s", timeout_s);
  return 1;
}

int send(runtime::Participant& p, msg::OperatorAction action, const Options& o,
         double repeat_for_s = 0) {
  // A command for one component waits until that component's heartbeat is heard: its
  // participant is discovered then, and its reader of operator/command with it. (In a cell of
  // seven command readers, the 500 ms quiet rule below alone once sent a MOVE_TO that the
  // gateway, discovered last on a loaded host, never got.)
  std::atomic<bool> target_heard{o.target.empty()};
  runtime::Subscriber<msg::Health> health(p, "health", QosKind::kLatched,
                                          [&](const msg::Health& m, const runtime::SampleMeta&) {
                                            if (m.name().to_string() == o.target)
                                              target_heard = true;
                                          });
  runtime::Publisher<msg::OperatorCommand> pub(p, "operator/command", QosKind::kEvent);
  const auto heard_until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!target_heard && std::chrono::steady_clock::now() < heard_until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!target_heard) {
    spdlog::warn("no heartbeat from {} in 5 s: sending anyway", o.target);
  }
  // Wait for the subscribers to match: a command sent into the void is lost.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (pub.matched() == 0 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (pub.matched() == 0) {
    spdlog::error("no component listens on operator/command (is the cell running on domain {}?)",
                  p.domain_id());
    return 1;
  }
  // Every reader must match before the command goes out (volatile: a reader matched later never
  // gets it), and a running cell's readers match one by one as discovery proceeds: wait until no
  // new one has matched for 500 ms. 200 ms after the first match lost a TEACH to ibvs_servo when
  // the gateway matched first.
  int seen = pub.matched();
  auto quiet_since = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - quiet_since < std::chrono::milliseconds(500) &&
         std::chrono::steady_clock::now() < until + std::chrono::seconds(5)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (pub.matched() != seen) {
      seen = pub.matched();
      quiet_since = std::chrono::steady_clock::now();
    }
  }
  msg::OperatorCommand c;
  c.target(o.target);
  c.action(action);
  c.values(o.values);
  c.text(o.text);
  c.issuer("vigor op");
  uint64_t seq = 0;
  const auto end =
      std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                             std::chrono::duration<double>(repeat_for_s));
  do {
    c.header().stamp_ns(runtime::now_ns());
    c.header().seq(++seq);
    pub.publish(c);
    if (repeat_for_s <= 0) break;
  } while (!runtime::StopSignal::wait_for(std::chrono::nanoseconds(int64_t(1e9 / o.rate_hz))) &&
           std::chrono::steady_clock::now() < end);
  // A reader this writer matched may not have matched the writer yet: it drops the sample and
  // asks for it again after the next heartbeat (100 ms for commands). Exiting before that loses
  // the command, as a sleep of 200 ms did for a TEACH.
  if (!pub.wait_for_acknowledgments(std::chrono::seconds(3))) {
    spdlog::error("the command was not acknowledged by every component within 3 s");
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  runtime::StopSignal::install();
  CLI::App app{"Operator commands for a VIGOR-DDS cell.", "vigor op"};
  app.require_subcommand(1);
  Options o;
  std::string log_level = "warn";
  app.add_option("--domain", o.domain, "DDS domain id (default: $VIGOR_DOMAIN_ID or 0)");
  app.add_option("--dds-profiles", o.profiles, "Fast DDS XML profiles");
  app.add_option("--log-level", log_level, "Log level")->capture_default_str();
  // Each subcommand has its own default addressee; --target overrides it.
  std::map<CLI::App*, std::string> targets;
  auto add_target = [&](CLI::App* s, const std::string& def) {
    targets[s] = def;
    s->add_option("--target", targets[s], "Component the command is for (empty: every one)")
        ->capture_default_str();
  };

  auto* status = app.add_subcommand("status", "Print the robot's and every component's state");
  status->add_flag("--once", o.once, "Print once and exit (default: once a second until Ctrl-C)");
  auto* arm = app.add_subcommand("arm", "Let the gateway accept velocity screws");
  auto* disarm = app.add_subcommand("disarm", "Refuse screws and hold still");
  auto* stop = app.add_subcommand("stop", "Controlled stop of everything; latched until 'clear'");
  stop->add_option("--reason", o.text, "Why (kept in the robot's status)");
  auto* clear = app.add_subcommand("clear", "Clear the gateway's latched stop reason");
  auto* teach = app.add_subcommand(
      "teach",
      "Teach the servo its target: pose_servo stores the current tracked pose, ibvs_servo the "
      "patches' current image position, goal_transfer the reference pair (workpiece and effector)");
  auto* goal = app.add_subcommand(
      "goal", "Ask goal_transfer for the servo's goal from the current stereo pair (before ARM)");
  auto* jog_joint =
      app.add_subcommand("jog-joint", "Jog in joint space while the command repeats (deadman)");
  jog_joint->add_option("velocities", o.values, "6 joint velocities, rad/s")
      ->required()
      ->expected(6);
  jog_joint->add_option("--duration", o.duration_s, "Seconds to keep jogging")
      ->capture_default_str();
  auto* jog_cart = app.add_subcommand(
      "jog-cartesian", "Jog the flange (base frame) while the command repeats (deadman)");
  jog_cart->add_option("twist", o.values, "vx vy vz wx wy wz (m/s, rad/s)")
      ->required()
      ->expected(6);
  jog_cart->add_option("--duration", o.duration_s, "Seconds to keep jogging")
      ->capture_default_str();
  auto* move_to =
      app.add_subcommand("move-to", "Move to a stored position or a joint position (rad)");
  move_to->add_option("position", o.move_target, "a stored position's name, or 6 joint angles, rad")
      ->required()
      ->expected(1, 6);
  move_to->add_flag("--wait", o.wait_arrival,
                    "Return when the move has ended (the gateway is disarmed again), exit 1 if it "
                    "stopped otherwise or took longer than --timeout");
  move_to->add_option("--timeout", o.timeout_s, "Seconds allowed with --wait")
      ->capture_default_str();
  auto* store =
      app.add_subcommand("store-position", "Store the robot's current joint position under a name");
  store->add_option("name", o.position_name, "Name (a letter, then letters, digits, _ or -)")
      ->required();
  auto* list = app.add_subcommand("positions", "List the stored positions");
  for (auto* s : {move_to, store, list}) {
    s->add_option(
         "--positions", o.positions_file,
         "Positions file (default: $VIGOR_POSITIONS_FILE, else $VIGOR_RUN_DIR/positions.yaml, "
         "else ./vigor_positions.yaml)")
        ->capture_default_str();
  }
  auto* set_pose = app.add_subcommand(
      "set-pose", "Give the tracker its pose: tx ty tz rx ry rz (camera <- object)");
  set_pose->add_option("pose", o.values, "tx ty tz (m) rx ry rz (rotation vector, rad)")
      ->required()
      ->expected(6);
  auto* snapshot = app.add_subcommand(
      "snapshot", "Ask every `vigor record --snapshot` to write its last seconds to a file now");
  snapshot->add_option("--reason", o.text, "Why (kept in the snapshot's metadata)");
  auto* turntable =
      app.add_subcommand("turntable", "Turn the simulated turntable to an angle (rad)");
  turntable->add_option("angle", o.values, "angle, rad")->required()->expected(1);
  auto* wait = app.add_subcommand(
      "wait", "Wait until a component's health stat reaches a threshold (scripts)");
  wait->add_option("--component", o.component, "Component name")->capture_default_str();
  wait->add_option("--stat", o.stat, "Health stat key")->capture_default_str();
  wait->add_option("--at-least", o.threshold, "Threshold")->capture_default_str();
  wait->add_option("--timeout", o.timeout_s, "Seconds")->capture_default_str();
  for (auto* s : {arm, disarm, clear, jog_joint, jog_cart, move_to, turntable}) {
    add_target(s, "robot_gateway");
  }
  add_target(teach, "pose_servo");
  add_target(set_pose, "edge_tracker");
  add_target(stop, "");
  add_target(snapshot, "");
  add_target(goal, "goal_transfer");

  CLI11_PARSE(app, argc, argv);
  runtime::setup_logging("op", log_level);
  for (const auto& [sub, target] : targets) {
    if (sub->parsed()) o.target = target;
  }
  for (double v : o.values) {
    if (!std::isfinite(v)) {
      spdlog::error("values must be finite numbers");
      return 2;
    }
  }

  try {
    if (list->parsed()) {
      const auto positions = operator_tool::StoredPositions::load(o.positions_file);
      for (const auto& [name, q] : positions.all()) {
        std::cout << name << ":";
        for (double v : q) std::cout << " " << v;
        std::cout << "\n";
      }
      return 0;
    }
    if (move_to->parsed()) o.values = resolve_move_target(o);
    runtime::Participant participant(
        runtime::ParticipantOptions{"vigor_op", o.domain, o.profiles, "vigor_participant"});
    if (status->parsed()) {
      CellView view(participant);
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));
      do {
        std::cout << view.describe() << std::flush;
        if (o.once) break;
        std::cout << "\n";
      } while (!runtime::StopSignal::wait_for(std::chrono::seconds(1)));
      return 0;
    }
    if (wait->parsed()) {
      CellView view(participant);
      const auto until =
          std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::nanoseconds>(
                                                 std::chrono::duration<double>(o.timeout_s));
      while (std::chrono::steady_clock::now() < until) {
        const auto v = view.stat(o.component, o.stat);
        if (v && *v >= o.threshold) {
          std::cout << o.component << " " << o.stat << " = " << *v << "\n";
          return 0;
        }
        if (runtime::StopSignal::wait_for(std::chrono::milliseconds(50))) return 1;
      }
      spdlog::error("timeout: {} {} did not reach {}", o.component, o.stat, o.threshold);
      return 1;
    }
    if (arm->parsed()) return send(participant, msg::OP_ARM, o);
    if (disarm->parsed()) return send(participant, msg::OP_DISARM, o);
    if (stop->parsed()) return send(participant, msg::OP_STOP, o);
    if (clear->parsed()) return send(participant, msg::OP_CLEAR, o);
    if (teach->parsed()) return send(participant, msg::OP_TEACH, o);
    if (jog_joint->parsed()) return send(participant, msg::OP_JOG_JOINT, o, o.duration_s);
    if (jog_cart->parsed()) return send(participant, msg::OP_JOG_CARTESIAN, o, o.duration_s);
    if (move_to->parsed()) {
      if (!o.wait_arrival) return send(participant, msg::OP_MOVE_TO, o);
      CellView view(participant);
      if (const int rc = send(participant, msg::OP_MOVE_TO, o); rc != 0) return rc;
      return wait_for_move(view, o.timeout_s);
    }
    if (store->parsed()) return store_position(participant, o);
    if (set_pose->parsed()) return send(participant, msg::OP_SET_POSE, o);
    if (turntable->parsed()) return send(participant, msg::OP_STEP_TURNTABLE, o);
    if (snapshot->parsed()) return send(participant, msg::OP_SNAPSHOT, o);
    if (goal->parsed()) return send(participant, msg::OP_COMPUTE_GOAL, o);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 2;
}
