#include "vigor/robot_gateway/gateway_core.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "vigor/kinematics/rx90.hpp"

namespace vigor::robot_gateway {

namespace {

constexpr double kAtRest = 1e-3;    // rad/s, per joint
constexpr double kMaxCycle = 0.05;  // s, longest plausible controller cycle

double ms(Nanoseconds d) { return static_cast<double>(d.count()) * 1e-6; }

JointVector to_joints(const controller_link::JointArray& a) { return Eigen::Map<const JointVector>(a.data()); }

controller_link::JointArray to_array(const JointVector& v) {
  controller_link::JointArray a{};
  for (int i = 0; i < kinematics::kJointCount; ++i) a[static_cast<size_t>(i)] = v[i];
  return a;
}

MotionGuardConfig guard_config(const GatewayParameters& p) {
  const auto rx90 = kinematics::rx90_description();
  MotionGuardConfig c;
  c.max_speed = rx90.limits.max_speed * p.joint_speed_fraction;
  c.acceleration = p.acceleration_limits();
  c.singularity = {p.singularity_slow, p.singularity_halt, p.singularity_leaving_multiplier};
  c.joint_limits.limits = rx90.limits;
  c.joint_limits.limits.max_speed = c.max_speed;
  c.joint_limits.deceleration = p.acceleration_limits();
  c.joint_limits.slow_margin = p.joint_limit_slow_margin;
  c.joint_limits.halt_margin = p.joint_limit_halt_margin;
  c.on = {p.guard_velocity, p.guard_acceleration, p.guard_joint_limits, p.guard_singularity};
  return c;
}

const GatewayParameters& validated(const GatewayParameters& p) {
  p.validate();
  if (!p.guard_velocity || !p.guard_acceleration || !p.guard_joint_limits || !p.guard_singularity ||
      !p.guard_deadline) {
    spdlog::warn(
        "robot_gateway: SAFETY GUARDS SWITCHED OFF (velocity {}, acceleration {}, "
        "joint limits {}, singularity {}, deadline {}): for tests only",
        p.guard_velocity, p.guard_acceleration, p.guard_joint_limits, p.guard_singularity,
        p.guard_deadline);
  }
  return p;
}

}  // namespace

GatewayCore::GatewayCore(const GatewayParameters& params, const Clock& clock)
    : params_(validated(params)),
      clock_(clock),
      mapper_(kinematics::rx90_model(), params_.calibrated_camera_from_flange(), params_.dls_epsilon,
              params_.dls_lambda_max),
      guards_(guard_config(params_)),
      screw_(params_, mapper_),
      jog_(params_, mapper_),
      move_(params_, guards_),
      ramp_(params_.stop_decelerations()) {}

void GatewayCore::apply(const Transition& t) {
  if (t.start_ramp) ramp_.start(last_command_, last_command_time_ns_);
  if (t.command_void) last_command_.setZero();
}

Outcome GatewayCore::refuse_screw(const std::string& reason) {
  ++refused_;
  ++refusals_since_log_;
  const Nanoseconds now = clock_.now();
  if (now - last_refusal_log_ >= std::chrono::seconds(1) || refusals_since_log_ == 1) {
    spdlog::warn("robot_gateway: screw refused: {} ({} refused since the last message)", reason,
                 refusals_since_log_);
    last_refusal_log_ = now;
    refusals_since_log_ = 0;
  }
  apply(modes_.screw_refused(reason));
  return {Outcome::kRefused, reason};
}

std::string GatewayCore::staleness(const ScrewInput& screw, Nanoseconds now) {
  if (!(params_.max_round_trip_ms > 0)) return "";
  const auto trip = round_trips_.round_trip(screw.joint_state_stamp_ns, now);
  if (!trip) {
    return "it echoes no robot/joint_state this gateway published in the last seconds "
           "(joint_state_stamp_ns " +
           std::to_string(screw.joint_state_stamp_ns) + ")";
  }
  round_trip_max_ = std::max(round_trip_max_, *trip);
  if (ms(*trip) > params_.max_round_trip_ms) {
    return "round trip " + std::to_string(ms(*trip)) + " ms exceeds screw.max_round_trip_ms " +
           std::to_string(params_.max_round_trip_ms);
  }
  return "";
}

Outcome GatewayCore::submit_screw(const ScrewInput& screw) {
  std::lock_guard lock(mutex_);
  if (auto why = screw_.refusal(screw); !why.empty()) return refuse_screw(why);
  const Nanoseconds now = clock_.now();
  const std::string stale = staleness(screw, now);
  if (modes_.source() != Source::kScrew) {
    return {Outcome::kIgnored, "not armed (" + to_string(modes_.mode()) + ")"};
  }
  if (!stale.empty()) {
    // Never acted on: a late command is one the servo computed from a view of the arm that no
    // longer holds. The stop is latched at once, with the reason an engineer needs.
    ++stale_;
    apply(modes_.latch("stale screw: " + stale));
    return {Outcome::kRefused, "stale: " + stale};
  }
  screw_.accept(screw.twist, now);
  return {};
}

void GatewayCore::joint_state_published(int64_t stamp_ns) {
  std::lock_guard lock(mutex_);
  round_trips_.published(stamp_ns, clock_.now());
}

double GatewayCore::take_round_trip_max_ms() {
  std::lock_guard lock(mutex_);
  const double out = round_trip_max_.count() < 0 ? -1.0 : ms(round_trip_max_);
  round_trip_max_ = Nanoseconds(-1);
  return out;
}

Outcome GatewayCore::arm() {
  std::lock_guard lock(mutex_);
  if (auto why = modes_.refusal(Mode::kArmed); !why.empty()) return {Outcome::kRefused, why};
  if (modes_.start(Mode::kArmed)) {
    screw_.arm(clock_.now());
    spdlog::info("robot_gateway: armed");
  }
  return {};
}

Outcome GatewayCore::disarm() {
  std::lock_guard lock(mutex_);
  apply(modes_.disarm());
  return {};
}

Outcome GatewayCore::stop(const std::string& reason) {
  std::lock_guard lock(mutex_);
  apply(modes_.latch("operator stop" + (reason.empty() ? std::string() : ": " + reason)));
  return {};
}

Outcome GatewayCore::stop_because(const std::string& reason) {
  std::lock_guard lock(mutex_);
  apply(modes_.latch(reason));
  return {};
}

Outcome GatewayCore::clear() {
  std::lock_guard lock(mutex_);
  const bool at_rest = !(joints_.velocity.cwiseAbs().maxCoeff() > kAtRest);
  return modes_.clear(at_rest, clock_.now());
}

Outcome GatewayCore::jog_joints(const JointVector& velocity) {
  std::lock_guard lock(mutex_);
  if (!velocity.allFinite()) return {Outcome::kRefused, "jog velocity is not finite"};
  if (auto why = modes_.refusal(Mode::kJogging); !why.empty()) return {Outcome::kRefused, why};
  jog_.jog_joints(velocity, clock_.now());
  modes_.start(Mode::kJogging);
  return {};
}

Outcome GatewayCore::jog_cartesian(const Twist& base_twist) {
  std::lock_guard lock(mutex_);
  if (!base_twist.allFinite()) return {Outcome::kRefused, "jog twist is not finite"};
  if (auto why = modes_.refusal(Mode::kJogging); !why.empty()) return {Outcome::kRefused, why};
  jog_.jog_cartesian(base_twist, clock_.now());
  modes_.start(Mode::kJogging);
  return {};
}

Outcome GatewayCore::move_to(const JointVector& goal) {
  std::lock_guard lock(mutex_);
  if (!goal.allFinite()) return {Outcome::kRefused, "move-to target is not finite"};
  if (auto why = modes_.refusal(Mode::kMoving); !why.empty()) return {Outcome::kRefused, why};
  if (auto why = move_.refusal(goal); !why.empty()) return {Outcome::kRefused, why};
  const double duration = move_.start(joints_.position, goal, joints_.controller_time_ns);
  modes_.start(Mode::kMoving);
  spdlog::info("robot_gateway: moving to a joint position in {:.2f} s", duration);
  return {};
}

void GatewayCore::on_connected(uint32_t cycle_period_ns) {
  std::lock_guard lock(mutex_);
  last_command_.setZero();
  if (cycle_period_ns > 0) nominal_dt_ = static_cast<double>(cycle_period_ns) * 1e-9;
  modes_.on_connected();
}

void GatewayCore::on_disconnected(const std::string& reason) {
  std::lock_guard lock(mutex_);
  apply(modes_.on_disconnected(reason));
}

MotionDemand GatewayCore::drive(Source source, Nanoseconds now) const {
  switch (source) {
    case Source::kScrew:
      return screw_.demand(joints_.position, now, nominal_dt_);
    case Source::kJog:
      return jog_.demand(joints_.position, now);
    case Source::kMoveTo:
      return move_.demand(joints_.position, joints_.controller_time_ns);
    case Source::kStopRamp:
      return ramp_.demand(joints_.controller_time_ns);
    case Source::kNone:
      break;
  }
  return {};
}

MotionDemand GatewayCore::demand(Nanoseconds now) {
  const Source before = modes_.source();
  MotionDemand d = drive(before, now);
  apply(modes_.on_event(d.report));
  // A stop that begins now already ramps: its first command is one cycle down the ramp.
  if (before != Source::kStopRamp && modes_.source() == Source::kStopRamp) {
    d = drive(Source::kStopRamp, now);
    apply(modes_.on_event(d.report));
  }
  return d;
}

GuardedVelocity GatewayCore::guarded(const MotionDemand& demand) const {
  GuardInputs in;
  in.desired = demand.qdot;
  in.q = joints_.position;
  in.previous = last_command_;
  in.dt = dt_;
  in.cartesian = demand.cartesian;
  in.condition_now = demand.condition_now;
  in.condition_ahead = demand.condition_ahead;
  return apply_motion_guards(in, guards_);
}

controller_link::Command GatewayCore::on_state(uint64_t state_sequence, const controller_link::State& state) {
  std::lock_guard lock(mutex_);
  const Nanoseconds now = clock_.now();
  dt_ = modes_.have_state()
            ? static_cast<double>(state.cycle_time_ns - joints_.controller_time_ns) * 1e-9
            : nominal_dt_;
  if (!(dt_ > 0) || dt_ > kMaxCycle) dt_ = nominal_dt_;
  joints_.cycle_index = state.cycle_index;
  joints_.controller_time_ns = state.cycle_time_ns;
  joints_.received_ns = now.count();
  joints_.position = to_joints(state.position);
  joints_.velocity = to_joints(state.velocity);
  joints_.turntable_angle = state.turntable_angle;
  apply(modes_.on_controller_state(state.status, state.faults, now));

  const MotionDemand d = demand(now);
  condition_ = d.cartesian ? d.condition_now : mapper_.condition(joints_.position);
  uint32_t limits = d.limits;
  JointVector v = JointVector::Zero();
  switch (modes_.source()) {
    case Source::kScrew:
    case Source::kJog:
    case Source::kMoveTo: {
      const GuardedVelocity g = guarded(d);
      v = g.qdot;
      limits |= g.active_limits;
      break;
    }
    case Source::kStopRamp:  // the ramp is already within the limits it started from
      v = d.qdot;
      limits |= modes_.stop_limit_bits();
      break;
    case Source::kNone:
      limits |= modes_.stop_limit_bits();
      break;
  }
  if (!v.allFinite()) {
    apply(modes_.latch("internal error: non-finite joint velocity"));
    v.setZero();
  }
  last_command_ = v;
  last_command_time_ns_ = state.cycle_time_ns;
  joints_.commanded = v;
  active_limits_ = limits;

  controller_link::Command c;
  c.state_sequence = state_sequence;
  c.velocity = to_array(v);
  if (modes_.rearming() && v.isZero(0)) c.flags |= controller_link::command_flag::kRearm;
  return c;
}

GatewayStatus GatewayCore::status() const {
  std::lock_guard lock(mutex_);
  GatewayStatus s;
  s.mode = modes_.mode();
  s.controller_connected = modes_.connected();
  s.controller_status = modes_.controller_status();
  s.controller_faults = modes_.controller_faults();
  s.active_limits = active_limits_;
  s.stop_reason = modes_.stop_reason();
  s.jacobian_condition = condition_;
  if (const auto& t = screw_.last_accepted()) s.command_age_ms = ms(clock_.now() - *t);
  s.commands_refused = refused_;
  s.screws_stale = stale_;
  s.rearming_controller = modes_.rearming();
  return s;
}

GatewayJointState GatewayCore::joint_state() const {
  std::lock_guard lock(mutex_);
  return joints_;
}

}  // namespace vigor::robot_gateway
