#include "vigor/robot_sim/sim_parameters.hpp"

#include "vigor/kinematics/rx90.hpp"

namespace vigor::robot_sim {

namespace {
kinematics::JointVector to_joints(const std::vector<double>& v) {
  return Eigen::Map<const kinematics::JointVector>(v.data());
}
std::vector<double> from_joints(const kinematics::JointVector& q) {
  return {q.data(), q.data() + q.size()};
}
}  // namespace

void SimParameters::declare(runtime::Parameters& p) {
  using runtime::Range;
  p.declare("name", name, "robot_sim", "controller name sent in the Hello message");
  p.declare("link.address", address, "127.0.0.1",
            "address to listen on (0.0.0.0: every interface)");
  p.declare("link.port", port, 30010, "TCP port to listen on; 0 picks a free one (printed)",
            Range{0, 65535});
  p.declare("cycle_ms", cycle_ms, 4.0, "control cycle, ms (one State per cycle)", Range{0.5, 100});
  p.declare("watchdog.missed_cycles", watchdog_missed_cycles, 5,
            "consecutive cycles without an on-time Command before the arm stops by itself",
            Range{1, 1000});
  p.declare("watchdog.rearm_fresh_cycles", rearm_fresh_cycles, 5,
            "consecutive on-time Commands needed before a re-arm request is honoured",
            Range{1, 1000});
  p.declare("command_latency_ms", command_latency_ms, 0.0,
            "delay between receiving a Command and applying it, ms", Range{0, 1000});
  p.declare("limits.speed_scale", speed_scale, 1.0,
            "fraction of the nominal RX90 joint speed limits enforced", Range{0.01, 1});
  p.declare("limits.acceleration", acceleration_limit, {15, 15, 15, 20, 20, 30},
            "joint acceleration limit, rad/s^2", 6, Range{0.01, 1000});
  p.declare("watchdog.stop_deceleration", stop_deceleration, {10, 10, 10, 15, 15, 20},
            "deceleration of the watchdog's stop, rad/s^2 per joint", 6, Range{0.01, 1000});
  p.declare("encoder_noise", encoder_noise, 1e-6,
            "standard deviation of the joint position noise in States, rad", Range{0, 0.01});
  p.declare("noise_seed", noise_seed, 1, "seed of the encoder noise", Range{0, 2e9});
  p.declare("initial_joints", initial_joints, from_joints(kinematics::rx90_ready_joints()),
            "joint positions at start, rad (default: the RX90 ready pose)", 6);
  cell.declare(p);
  p.declare("log.csv", csv_log, "", "CSV file of every cycle (index, time, q, qdot); empty: none");
}

void SimParameters::validate() const {
  const auto limits = kinematics::rx90_description().limits;
  for (int i = 0; i < kinematics::kJointCount; ++i) {
    const double q = initial_joints[static_cast<size_t>(i)];
    if (q < limits.lower[i] || q > limits.upper[i]) {
      throw runtime::ConfigError("initial_joints[" + std::to_string(i) + "]: " + std::to_string(q) +
                                 " rad is outside joint " + std::to_string(i + 1) + "'s limits [" +
                                 std::to_string(limits.lower[i]) + ", " +
                                 std::to_string(limits.upper[i]) + "] rad");
    }
  }
}

kinematics::JointVector SimParameters::initial_q() const { return to_joints(initial_joints); }
kinematics::JointVector SimParameters::acceleration() const {
  return to_joints(acceleration_limit);
}
kinematics::JointVector SimParameters::deceleration() const { return to_joints(stop_deceleration); }

ArmSimulatorConfig SimParameters::simulator() const {
  ArmSimulatorConfig c;
  c.limits = kinematics::rx90_description().limits;
  c.limits.max_speed *= speed_scale;
  c.acceleration = acceleration();
  c.deceleration = deceleration();
  c.watchdog_missed_cycles = watchdog_missed_cycles;
  c.rearm_fresh_cycles = rearm_fresh_cycles;
  c.encoder_noise = encoder_noise;
  c.noise_seed = static_cast<unsigned>(noise_seed);
  return c;
}

}  // namespace vigor::robot_sim
