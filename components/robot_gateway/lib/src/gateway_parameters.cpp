#include "vigor/robot_gateway/gateway_parameters.hpp"

#include "vigor/geometry/se3.hpp"

namespace vigor::robot_gateway {

void GatewayParameters::declare(runtime::Parameters& p) {
  using runtime::Range;
  p.declare("controller.host", controller_host, "127.0.0.1", "controller (robot_sim) address");
  p.declare("controller.port", controller_port, 30010, "controller TCP port", Range{1, 65535});
  p.declare("controller.connect_timeout_ms", connect_timeout_ms, 500.0,
            "give up one connection attempt after this long, ms", Range{10, 60000});
  p.declare("controller.backoff_initial_ms", backoff_initial_ms, 100.0,
            "first wait before reconnecting, ms (doubles per failure)", Range{1, 60000});
  p.declare("controller.backoff_max_ms", backoff_max_ms, 2000.0,
            "longest wait between reconnection attempts, ms", Range{1, 600000});
  p.declare("controller.state_timeout_ms", state_timeout_ms, 50.0,
            "no State for this long: the link is lost (closed, then reconnected), ms",
            Range{5, 10000});
  p.declare("controller.realtime_priority", realtime_priority, 0,
            "SCHED_FIFO priority of the thread that answers the controller's cycles (0: normal "
            "scheduling); only that thread, so DDS's threads never compete with it",
            Range{0, 99});
  p.declare("screw.frame_id", screw_frame, std::string(kCameraFrame),
            "the only frame id a VelocityScrew may carry: 'camera' (the eye-in-hand camera's body "
            "twist) or 'base' (the fixed-stereo servo's [V_R Omega_R]: w and the velocity of the "
            "point at the base origin, base axes)");
  p.declare("screw.deadline_ms", deadline_ms, 100.0,
            "hold the last accepted screw this long, then a controlled stop, ms", Range{1, 10000});
  p.declare("screw.max_round_trip_ms", max_round_trip_ms, 200.0,
            "a screw must echo a robot/joint_state this gateway published at most this long "
            "before the screw arrived (its joint_state_stamp_ns), else it is stale: a latched "
            "stop when armed. Measured on this host's clock only, so it holds whatever the offset "
            "between the hosts' clocks; bounds the one-way delay of the servo's command. 0: not "
            "checked (a sender that does not echo is then accepted)",
            Range{0, 10000});
  p.declare("screw.refuse_linear", refuse_linear, 1.0,
            "refuse (not saturate) a screw whose linear speed exceeds this, m/s", Range{0, 10});
  p.declare("screw.refuse_angular", refuse_angular, 3.0,
            "refuse (not saturate) a screw whose angular speed exceeds this, rad/s", Range{0, 30});
  p.declare("calibration.camera_from_flange.translation", camera_from_flange_translation, {0, 0.08, -0.05},
            "eye-in-hand calibration (what the gateway believes, paper §2.6): translation of camera_from_flange, m", 3, Range{-2, 2});
  p.declare("calibration.camera_from_flange.rotation", camera_from_flange_rotation, {0, 0, 0},
            "eye-in-hand calibration: rotation vector of camera_from_flange, rad", 3, Range{-4, 4});
  p.declare("limits.max_linear", max_linear, 0.25,
            "flange linear speed saturation (direction kept), m/s", Range{0.001, 2});
  p.declare("limits.max_angular", max_angular, 0.5,
            "flange angular speed saturation (direction kept), rad/s", Range{0.001, 6});
  p.declare("limits.joint_speed_fraction", joint_speed_fraction, 0.5,
            "joint speed limits as a fraction of the RX90's nominal ones", Range{0.01, 1});
  p.declare("limits.acceleration", acceleration, {4, 4, 4, 6, 6, 8},
            "joint acceleration limits, rad/s^2 (keep below the controller's)", 6,
            Range{0.01, 100});
  p.declare("limits.stop_deceleration", stop_deceleration, {6, 6, 6, 8, 8, 10},
            "deceleration of the gateway's controlled stops, rad/s^2", 6, Range{0.01, 100});
  p.declare("joint_limits.slow_margin", joint_limit_slow_margin, 0.25,
            "distance to a joint limit where slowing starts, rad", Range{0.001, 1.5});
  p.declare("joint_limits.halt_margin", joint_limit_halt_margin, 0.05,
            "distance to a joint limit where the arm halts, rad", Range{0, 1});
  p.declare("singularity.slow", singularity_slow, 17.0,
            "Jacobian condition number where slowing starts (MoveIt Servo: 17)", Range{1, 1e6});
  p.declare("singularity.halt", singularity_halt, 30.0,
            "Jacobian condition number where the arm halts (MoveIt Servo: 30)", Range{1, 1e6});
  p.declare("singularity.leaving_multiplier", singularity_leaving_multiplier, 2.0,
            "thresholds are multiplied by this when the motion lowers the condition number",
            Range{1, 100});
  p.declare("dls.epsilon", dls_epsilon, 0.05,
            "damped least squares: damping starts when the smallest singular value is below",
            Range{0, 10});
  p.declare("dls.lambda_max", dls_lambda_max, 0.05,
            "damped least squares: damping factor at a singular value of 0", Range{0, 10});
  p.declare("jog.joint_speed", jog_joint_speed, 0.2, "joint jog speed limit, rad/s",
            Range{0.001, 2});
  p.declare("jog.linear", jog_linear, 0.05, "Cartesian jog linear speed limit, m/s",
            Range{0.0001, 0.5});
  p.declare("jog.angular", jog_angular, 0.2, "Cartesian jog angular speed limit, rad/s",
            Range{0.0001, 2});
  p.declare("jog.deadman_ms", jog_deadman_ms, 250.0,
            "a jog stops when no jog command came for this long, ms", Range{10, 5000});
  p.declare("move.speed_fraction", move_speed_fraction, 0.3,
            "move-to speed as a fraction of the gateway's joint speed limits", Range{0.01, 1});
  p.declare("move.acceleration", move_acceleration, 1.0, "move-to acceleration, rad/s^2",
            Range{0.01, 100});
  p.declare("move.position_gain", move_position_gain, 5.0,
            "move-to: feedback gain on the trapezoid's position, 1/s", Range{0, 100});
  p.declare("move.tolerance", move_tolerance, 2e-4, "move-to: arrival tolerance per joint, rad",
            Range{1e-7, 0.1});
  p.declare("move.settle_timeout_s", move_settle_timeout_s, 3.0,
            "move-to: give up this long after the trapezoid ended, s", Range{0.01, 60});
  p.declare("guards.velocity", guard_velocity, true, "velocity saturation on (tests only: off)");
  p.declare("guards.acceleration", guard_acceleration, true,
            "acceleration limit on (tests only: off)");
  p.declare("guards.joint_limits", guard_joint_limits, true,
            "joint-limit margins on (tests only: off)");
  p.declare("guards.singularity", guard_singularity, true,
            "singularity guard on (tests only: off)");
  p.declare("guards.deadline", guard_deadline, true, "command deadline on (tests only: off)");
}

void GatewayParameters::validate() const {
  auto fail = [](const std::string& what) { throw runtime::ConfigError(what); };
  if (singularity_halt <= singularity_slow) {
    fail("singularity.halt (" + std::to_string(singularity_halt) +
         ") must be above singularity.slow (" + std::to_string(singularity_slow) + ")");
  }
  if (joint_limit_slow_margin <= joint_limit_halt_margin) {
    fail("joint_limits.slow_margin must be above joint_limits.halt_margin");
  }
  if (backoff_max_ms < backoff_initial_ms) {
    fail("controller.backoff_max_ms must be at least controller.backoff_initial_ms");
  }
  if (screw_frame != kCameraFrame && screw_frame != kBaseFrame) {
    fail("screw.frame_id '" + screw_frame + "' is neither '" + kCameraFrame + "' nor '" +
         kBaseFrame + "'");
  }
  if (refuse_linear < max_linear || refuse_angular < max_angular) {
    fail(
        "screw.refuse_linear/angular must be at least limits.max_linear/angular "
        "(screws between the two are saturated, above them refused)");
  }
}

Eigen::Isometry3d GatewayParameters::calibrated_camera_from_flange() const {
  const auto& t = camera_from_flange_translation;
  const auto& r = camera_from_flange_rotation;
  return geometry::from_translation_rotvec({t[0], t[1], t[2]}, {r[0], r[1], r[2]});
}

kinematics::JointVector GatewayParameters::acceleration_limits() const {
  return Eigen::Map<const kinematics::JointVector>(acceleration.data());
}

kinematics::JointVector GatewayParameters::stop_decelerations() const {
  return Eigen::Map<const kinematics::JointVector>(stop_deceleration.data());
}

GatewayParameters default_gateway_parameters() {
  GatewayParameters g;
  runtime::Parameters p("robot_gateway");
  g.declare(p);
  g.validate();
  return g;
}

}  // namespace vigor::robot_gateway
