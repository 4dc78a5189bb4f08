#pragma once
// ARMED's motion source: follows the servo's velocity screws. Holds the last valid screw until
// screw.deadline_ms after it (or after arming, if none came), then reports the missed deadline.
// The screw is saturated to motion.max_linear / max_angular (direction kept) and mapped to joint
// velocities by damped least squares (screw_mapper.hpp).
#include <optional>
#include <string>

#include "vigor/robot_gateway/clock.hpp"
#include "vigor/robot_gateway/gateway_parameters.hpp"
#include "vigor/robot_gateway/motion_source.hpp"
#include "vigor/robot_gateway/screw_mapper.hpp"

namespace vigor::robot_gateway {

struct ScrewInput {
  std::string frame_id;
  Twist twist = Twist::Zero();  // (v, w), the camera's body twist
  int64_t joint_state_stamp_ns = 0;  // the newest robot/joint_state the sender had (round_trip.hpp)
};

class ScrewSource {
 public:
  ScrewSource(const GatewayParameters& params, const ScrewMapper& mapper);

  // Why `screw` is refused in any mode: frame id, NaN or infinite, beyond screw.refuse_* ("" if
  // it is valid).
  std::string refusal(const ScrewInput& screw) const;
  // Armed at `now`: only screws that arrive from now on count, and the deadline runs from now.
  void arm(Nanoseconds now);
  void accept(const Twist& twist, Nanoseconds now);
  const std::optional<Nanoseconds>& last_accepted() const { return screw_time_; }

  // `cycle_s`: the controller's nominal cycle, by which the deadline is checked early.
  MotionDemand demand(const JointVector& q, Nanoseconds now, double cycle_s) const;

 private:
  const GatewayParameters& params_;
  const ScrewMapper& mapper_;
  Twist screw_ = Twist::Zero();
  std::optional<Nanoseconds> screw_time_;
  Nanoseconds armed_time_{0};
};

}  // namespace vigor::robot_gateway
