#pragma once
// Deterministic harness for GatewayCore: a fake clock and an ideal controller that integrates
// exactly what it is commanded, one 4 ms cycle per step.

#include <vector>

#include "vigor/robot_gateway/gateway_core.hpp"
#include "vigor/kinematics/rx90.hpp"

namespace vigor::robot_gateway::testing {

inline GatewayParameters parameters_with(std::initializer_list<const char*> overrides) {
  GatewayParameters g;
  runtime::Parameters p("robot_gateway_test");
  g.declare(p);
  // The screws of these tests echo no joint state: the round trip is tested on its own, with
  // the check switched back on.
  p.set_override("screw.max_round_trip_ms=0");
  for (const char* o : overrides) p.set_override(o);
  g.validate();
  return g;
}

class IdealController {
 public:
  static constexpr double kDt = 0.004;

  IdealController(GatewayCore& core, FakeClock& clock, const JointVector& q0)
      : core_(core), clock_(clock), q_(q0) {
    core_.on_connected(4'000'000);
  }

  // One cycle: State out, Command back, integrate it. Returns the command.
  JointVector step() {
    controller_link::State s;
    s.cycle_index = cycle_;
    s.cycle_time_ns = 1'000'000'000ULL + cycle_ * 4'000'000ULL;
    s.status = status;
    s.faults = faults;
    for (int i = 0; i < 6; ++i) {
      s.position[static_cast<size_t>(i)] = q_[i];
      s.velocity[static_cast<size_t>(i)] = v_[i];
    }
    const controller_link::Command c = core_.on_state(++sequence_, s);
    last_flags = c.flags;
    EXPECT_EQ(c.state_sequence, sequence_);
    JointVector v = Eigen::Map<const JointVector>(c.velocity.data());
    if (status == controller_link::ControllerStatus::kFaulted || status == controller_link::ControllerStatus::kStopping) {
      v.setZero();  // a stopped controller ignores commands
    }
    v_ = v;
    q_ += v * kDt;
    ++cycle_;
    clock_.advance(std::chrono::milliseconds(4));
    history.push_back(v);
    return v;
  }

  void run(int cycles) {
    for (int i = 0; i < cycles; ++i) step();
  }

  const JointVector& q() const { return q_; }
  const JointVector& v() const { return v_; }

  controller_link::ControllerStatus status = controller_link::ControllerStatus::kRunning;
  uint32_t faults = 0;
  uint32_t last_flags = 0;
  std::vector<JointVector> history;

 private:
  GatewayCore& core_;
  FakeClock& clock_;
  JointVector q_;
  JointVector v_ = JointVector::Zero();
  uint64_t cycle_ = 0;
  uint64_t sequence_ = 0;
};

inline ScrewInput camera_screw(double vx, double vy, double vz, double wx, double wy, double wz) {
  ScrewInput s;
  s.frame_id = "camera";
  s.twist << vx, vy, vz, wx, wy, wz;
  return s;
}

}  // namespace vigor::robot_gateway::testing
