// robot_gateway: the control PC's end of the robot. VelocityScrew and OperatorCommand in,
// JointState and RobotStatus out; the controller link (TCP) to the VME side. Every decision is
// GatewayCore's (lib/); this file only wires it to topics.
#include <spdlog/spdlog.h>

#include <atomic>
#include <thread>

#include "vigor/runtime/priority_inheriting_mutex.hpp"
#include "vigor/robot_gateway/arm_interlocks.hpp"
#include "vigor/robot_gateway/controller_client.hpp"
#include "vigor/robot_gateway/gateway_core.hpp"
#include "vigor/runtime/component.hpp"
#include "vigor/runtime/latest_value.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/robot_mode.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"

namespace vigor::robot_gateway {
namespace {

struct GatewayConfig {
  GatewayParameters core;
  std::string screw_topic, command_topic, joint_state_topic, status_topic, interlocks;
  double status_rate_hz = 0, interlock_max_age_ms = 0;

  void declare(runtime::Parameters& p) {
    core.declare(p);
    p.declare("topics.screw", screw_topic, "robot/cmd_screw", "VelocityScrew input");
    p.declare("topics.command", command_topic, "operator/command", "OperatorCommand input");
    p.declare("topics.joint_state", joint_state_topic, "robot/joint_state",
              "JointState output (every controller cycle)");
    p.declare("topics.status", status_topic, "robot/status", "RobotStatus output");
    p.declare("status_rate_hz", status_rate_hz, 20.0,
              "RobotStatus rate (also published at once on every change of mode)", {1.0, 1000.0});
    p.declare("arm.interlocks", interlocks, "",
              "component.stat, comma-separated: each must be 1 in that component's heartbeat to "
              "arm, and a stop is latched when one falls while armed (e.g. "
              "goal_transfer.goal_ready); empty or none: none");
    p.declare("arm.interlock_max_age_ms", interlock_max_age_ms, 3000.0,
              "an interlock's heartbeat older than this fails it", {100.0, 60000.0});
  }
};

// The core's Mode is RobotStatus.mode value for value, and runtime::robot_mode_name spells both.
static_assert(static_cast<uint32_t>(Mode::kDisconnected) == msg::ROBOT_DISCONNECTED &&
              static_cast<uint32_t>(Mode::kDisarmed) == msg::ROBOT_DISARMED &&
              static_cast<uint32_t>(Mode::kArmed) == msg::ROBOT_ARMED &&
              static_cast<uint32_t>(Mode::kStopping) == msg::ROBOT_STOPPING &&
              static_cast<uint32_t>(Mode::kJogging) == msg::ROBOT_JOGGING &&
              static_cast<uint32_t>(Mode::kMoving) == msg::ROBOT_MOVING &&
              static_cast<uint32_t>(Mode::kFault) == msg::ROBOT_FAULT);
static_assert(runtime::kRobotModeNames.size() == msg::ROBOT_FAULT + 1,
              "a RobotMode without a name in vigor/runtime/robot_mode.hpp");

msg::RobotMode to_msg(Mode m) { return static_cast<msg::RobotMode>(m); }

class RobotGateway {
 public:
  RobotGateway(runtime::Context& ctx, const GatewayConfig& config)
      : ctx_(ctx),
        config_(config),
        core_(config.core, clock_),
        client_(core_, config.core),
        joint_pub_(ctx.participant(), config.joint_state_topic, runtime::QosKind::kState),
        status_pub_(ctx.participant(), config.status_topic, runtime::QosKind::kLatched),
        interlocks_(parse_interlocks(config.interlocks),
                    static_cast<std::int64_t>(config.interlock_max_age_ms * 1e6)),
        screw_sub_(
            ctx.participant(), config.screw_topic, runtime::QosKind::kCommand,
            [this](const msg::VelocityScrew& m, const runtime::SampleMeta&) { on_screw(m); },
            std::chrono::milliseconds(static_cast<int>(config.core.deadline_ms))),
        command_sub_(
            ctx.participant(), config.command_topic, runtime::QosKind::kEvent,
            [this](const msg::OperatorCommand& m, const runtime::SampleMeta&) { on_command(m); }) {
    if (!interlocks_.empty()) {
      health_sub_ = std::make_unique<runtime::Subscriber<msg::Health>>(
          ctx.participant(), "health", runtime::QosKind::kLatched,
          [this](const msg::Health& m, const runtime::SampleMeta&) { on_health(m); });
      ctx.every(std::chrono::milliseconds(100), [this] { check_interlocks(); });
      spdlog::info("robot_gateway: arming requires {}", config.interlocks);
    }
    // The controller-link thread logs a latched stop: never onto a blocked stderr pipe.
    runtime::log_without_blocking();
    // The controller-link thread (real-time) only counts and posts; this thread does the DDS
    // writes. The count is the heartbeat's rx.controller_link (lock-free).
    auto& link_input = ctx.participant().inputs().input("controller_link");
    client_.set_cycle_observer([this, &link_input](const GatewayJointState& j,
                                                   const GatewayStatus& s) {
      link_input.heard();
      cycles_.post({j, s});
    });
    cycle_publisher_ = std::thread([this] {
      while (!stopping_) {
        if (const auto c = cycles_.take(std::chrono::milliseconds(100))) on_cycle(c->joints, c->status);
      }
    });
    client_.start();
    ctx.every(std::chrono::nanoseconds(static_cast<int64_t>(1e9 / config.status_rate_hz)),
              [this] { publish_status(core_.status()); });
    ctx.every(std::chrono::seconds(1), [this] { report_screw_gaps(); });
  }
  ~RobotGateway() {
    health_sub_.reset();
    client_.stop();
    stopping_ = true;
    cycles_.close();
    if (cycle_publisher_.joinable()) cycle_publisher_.join();
  }

 private:
  void on_screw(const msg::VelocityScrew& m) {
    note_screw_arrival();
    ScrewInput in;
    in.frame_id = m.header().frame_id().to_string();
    // No validation here on purpose: refusing NaN and out-of-range screws is the core's job,
    // with its own counting and latching.
    in.twist << m.linear()[0], m.linear()[1], m.linear()[2], m.angular()[0], m.angular()[1],
        m.angular()[2];
    in.joint_state_stamp_ns = m.joint_state_stamp_ns();
    const Outcome o = core_.submit_screw(in);
    if (o.kind == Outcome::kRefused) ctx_.health().set(msg::HEALTH_WARNING, o.reason);
  }

  // The largest gap between two screws arriving, over the last second, for the Health
  // heartbeat: a stream that pauses shows here (and in a recording) before the deadline stops
  // the arm.
  void note_screw_arrival() {
    const int64_t now = runtime::monotonic_ns();
    std::lock_guard lock(gap_mutex_);
    if (last_screw_rx_ns_ > 0) {
      gap_max_ns_ = std::max(gap_max_ns_, now - last_screw_rx_ns_);
    }
    last_screw_rx_ns_ = now;
  }
  void on_health(const msg::Health& m) {
    std::map<std::string, double> stats;
    for (const auto& kv : m.stats()) stats[kv.key().to_string()] = kv.value();
    interlocks_.heard(m.name().to_string(), stats, m.message().to_string(), runtime::monotonic_ns());
    check_interlocks();
  }

  // While armed, an interlock that falls (or whose heartbeat stops) latches a controlled stop.
  void check_interlocks() {
    if (core_.status().mode != Mode::kArmed) return;
    const std::string why = interlocks_.why_not(runtime::monotonic_ns());
    if (why.empty()) return;
    spdlog::warn("robot_gateway: {}: stopping", why);
    core_.stop_because(why);
    publish_status(core_.status());
  }

  void report_screw_gaps() {
    std::lock_guard lock(gap_mutex_);
    ctx_.health().set_stat("screw_gap_max_ms", static_cast<double>(gap_max_ns_) / 1e6);
    // When the last screw arrived (this host's monotonic clock, exact in a double for 104 days):
    // after a deadline stop, the start of the deadline as the gateway saw it.
    ctx_.health().set_stat("last_screw_rx_ns", static_cast<double>(last_screw_rx_ns_));
    gap_max_ns_ = 0;
    // The longest round trip (a joint state out, the screw echoing it in) of the last second:
    // twice the link's one-way delay plus the servo's reaction; -1 when no screw echoed one.
    ctx_.health().set_stat("round_trip_max_ms", core_.take_round_trip_max_ms());
    ctx_.health().set_stat("screws_stale", static_cast<double>(core_.status().screws_stale));
    // The controller's cycle answered: the figure the controller's watchdog judges (one host).
    const auto answers = client_.answer_latency().summary();
    ctx_.health().set_stat("answers", static_cast<double>(answers.count));
    ctx_.health().set_stat("answer_p50_ms", answers.p50_ms);
    ctx_.health().set_stat("answer_p99_ms", answers.p99_ms);
    ctx_.health().set_stat("answer_max_ms", answers.max_ms);
    ctx_.health().set_stat("states_skipped", static_cast<double>(client_.states_skipped()));
    ctx_.health().set_stat("link_loop_gap_max_ms",
                           static_cast<double>(client_.loop_gap_max_ns()) * 1e-6);
  }

  void on_command(const msg::OperatorCommand& m) {
    const std::string target = m.target().to_string();
    if (!target.empty() && target != ctx_.name()) return;
    const auto& v = m.values();
    auto joints = [&]() -> std::optional<JointVector> {
      if (v.size() != 6) return std::nullopt;
      JointVector q;
      for (int i = 0; i < 6; ++i) q(i) = v[i];
      return q;
    };
    Outcome o;
    switch (m.action()) {
      case msg::OP_ARM:
        if (const std::string why = interlocks_.why_not(runtime::monotonic_ns()); !why.empty()) {
          o = Outcome{Outcome::kRefused, why};
        } else {
          o = core_.arm();
        }
        break;
      case msg::OP_DISARM:
        o = core_.disarm();
        break;
      case msg::OP_STOP:
        o = core_.stop(m.text().to_string());
        break;
      case msg::OP_CLEAR:
        o = core_.clear();
        break;
      case msg::OP_JOG_JOINT:
        o = joints() ? core_.jog_joints(*joints())
                     : Outcome{Outcome::kRefused, "JOG_JOINT needs 6 values"};
        break;
      case msg::OP_JOG_CARTESIAN:
        o = joints() ? core_.jog_cartesian(*joints())
                     : Outcome{Outcome::kRefused, "JOG_CARTESIAN needs 6 values"};
        break;
      case msg::OP_MOVE_TO:
        o = joints() ? core_.move_to(*joints())
                     : Outcome{Outcome::kRefused, "MOVE_TO needs 6 values"};
        break;
      case msg::OP_STEP_TURNTABLE:
        if (v.size() == 1 && std::isfinite(v[0])) {
          client_.request_turntable(v[0]);
        } else {
          o = Outcome{Outcome::kRefused, "STEP_TURNTABLE needs 1 finite value"};
        }
        break;
      default:
        return;  // for other components
    }
    const bool jog = m.action() == msg::OP_JOG_JOINT || m.action() == msg::OP_JOG_CARTESIAN;
    if (!o.accepted()) {
      spdlog::warn("operator command {} from {} {}: {}", static_cast<int>(m.action()),
                   m.issuer().to_string(), o.kind == Outcome::kRefused ? "refused" : "ignored",
                   o.reason);
    } else if (!jog) {
      spdlog::info("operator command {} from {} accepted", static_cast<int>(m.action()),
                   m.issuer().to_string());
    }
    publish_status(core_.status());
  }

  void on_cycle(const GatewayJointState& j, const GatewayStatus& s) {
    msg::JointState js;
    const int64_t stamp = runtime::now_ns();
    js.header().stamp_ns(stamp);
    js.header().frame_id("base");
    js.header().seq(++joint_seq_);
    js.cycle_index(j.cycle_index);
    static const std::vector<std::string> names = {"j1", "j2", "j3", "j4", "j5", "j6", "turntable"};
    std::vector<eprosima::fastrtps::fixed_string<32>> n(names.begin(), names.end());
    js.name(n);
    std::vector<double> q(j.position.data(), j.position.data() + 6);
    q.push_back(j.turntable_angle);
    js.position(q);
    // One entry per name in every array. The turntable's velocity is 0: the controller link
    // reports only its angle, and it is stepped to angles, never commanded a velocity.
    std::vector<double> v(j.velocity.data(), j.velocity.data() + 6);
    v.push_back(0.0);
    js.velocity(v);
    std::vector<double> commanded(j.commanded.data(), j.commanded.data() + 6);
    commanded.push_back(0.0);
    js.commanded_velocity(commanded);
    // Before the write: a servo may echo it before publish() returns.
    core_.joint_state_published(stamp);
    joint_pub_.publish(js);
    bool changed = false;
    {
      std::lock_guard lock(status_mutex_);
      changed = s.mode != last_mode_;
    }
    if (changed) publish_status(s);
  }

  void publish_status(const GatewayStatus& s) {
    std::lock_guard lock(status_mutex_);
    msg::RobotStatus m;
    m.header().stamp_ns(runtime::now_ns());
    m.header().frame_id("base");
    m.header().seq(++status_seq_);
    m.mode(to_msg(s.mode));
    m.controller_connected(s.controller_connected);
    m.active_limits(s.active_limits);
    m.fault_code(s.controller_faults);
    m.stop_reason(s.stop_reason.substr(0, 255));
    m.jacobian_condition(s.jacobian_condition);
    m.command_age_ms(s.command_age_ms);
    m.commands_refused(s.commands_refused);
    status_pub_.publish(m);
    if (s.mode != last_mode_) {
      spdlog::info("mode {} -> {}{}", to_string(last_mode_), to_string(s.mode),
                   s.stop_reason.empty() ? "" : " (stop reason: " + s.stop_reason + ")");
      last_mode_ = s.mode;
    }
    auto& h = ctx_.health();
    h.set_stat("mode", static_cast<double>(m.mode()));
    h.set_stat("refused", static_cast<double>(s.commands_refused));
    h.set_stat("condition", s.jacobian_condition);
    if (!s.controller_connected) {
      h.set(msg::HEALTH_WARNING, "controller not connected");
    } else if (s.mode == Mode::kFault) {
      h.set(msg::HEALTH_WARNING, "stopped: " + s.stop_reason);
    } else {
      h.set(msg::HEALTH_OK, to_string(s.mode));
    }
  }

  runtime::Context& ctx_;
  const GatewayConfig& config_;
  SteadyClock clock_;
  GatewayCore core_;
  ControllerClient client_;
  runtime::Publisher<msg::JointState> joint_pub_;
  runtime::Publisher<msg::RobotStatus> status_pub_;
  struct Cycle {
    GatewayJointState joints;
    GatewayStatus status;
  };
  runtime::LatestValue<Cycle> cycles_;
  std::atomic<bool> stopping_{false};
  std::thread cycle_publisher_;
  vigor::runtime::PriorityInheritingMutex status_mutex_;  // the real-time thread writes it
  vigor::runtime::PriorityInheritingMutex gap_mutex_;
  int64_t last_screw_rx_ns_ = 0, gap_max_ns_ = 0;
  Mode last_mode_ = Mode::kDisconnected;
  uint64_t joint_seq_ = 0, status_seq_ = 0;
  // Before the subscriptions: their callbacks read it from the moment they exist.
  ArmInterlocks interlocks_;
  runtime::Subscriber<msg::VelocityScrew> screw_sub_;
  runtime::Subscriber<msg::OperatorCommand> command_sub_;
  std::unique_ptr<runtime::Subscriber<msg::Health>> health_sub_;
};

}  // namespace
}  // namespace vigor::robot_gateway

int main(int argc, char** argv) {
  return vigor::runtime::component_main<vigor::robot_gateway::RobotGateway,
                                        vigor::robot_gateway::GatewayConfig>(
      argc, argv, "robot_gateway",
      "Robot gateway: velocity screws in, joint velocities to the controller over TCP, with the "
      "safety chain (deadline, clamps, joint limits, singularity guard, arm/disarm).");
}
