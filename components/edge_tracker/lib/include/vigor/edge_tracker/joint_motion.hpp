#pragma once
// The eye-in-hand camera's motion between two instants, from the robot's reported joints: the
// search of a frame starts where the robot has carried the model's image, not where it was on the
// previous frame. A servo turning the camera at 0.35 rad/s moves the image by ~11 px between two
// frames at 25 Hz, about the edge search's range; the joints know that motion before the image
// shows it. With C(q) = base_from_flange(q) camera_from_flange^-1 (the hand-eye mount), a part
// fixed in the base is seen at t1 from the pose it had at t0 as
//   E(t1) = C(q(t1))^-1 C(q(t0)) E(t0).
// q(t0) comes from the joint-state history (linear between the two samples around t0), and
// q(t1) = q(t0) + the integral of the reported velocities from t0 to t1 (trapezoids, the last
// velocity held a little beyond the newest state: the image may be stamped after the latest state
// arrived, never further than `max_extrapolation_ns`). Differencing measured positions instead
// carried the encoders' noise into every frame's start at rest (20-60 urad a frame in the
// simulated cell) and spread the servo's final poses 0.04 mm where they spread 0.01 mm without
// prediction; the velocities are zero at rest.
#include <Eigen/Geometry>
#include <cstdint>
#include <deque>
#include <optional>
#include <vigor/kinematics/arm_model.hpp>
#include <vigor/kinematics/types.hpp>

namespace vigor::edge_tracker {

struct JointMotionConfig {
  int64_t history_ns = 2'000'000'000;          // joint states kept (the frames' latency fits)
  int64_t max_extrapolation_ns = 100'000'000;  // beyond the newest state: no prediction
  int64_t max_gap_ns = 100'000'000;  // two states farther apart than this: no interpolation
};

class JointMotion {
 public:
  // Throws std::invalid_argument if the mount is not a finite rigid transform or a duration is
  // not positive.
  JointMotion(kinematics::ArmModel arm, const Eigen::Isometry3d& camera_from_flange,
              JointMotionConfig config = {});

  // A joint-state sample (controller joints, rad and rad/s). Out-of-order or non-finite samples
  // are ignored (false).
  bool observe(int64_t stamp_ns, const kinematics::JointVector& q,
               const kinematics::JointVector& qdot);
  // Joints at `stamp_ns`, nullopt outside the history (see the header comment).
  std::optional<kinematics::JointVector> joints_at(int64_t stamp_ns) const;
  // The joints' change from `from_ns` to `to_ns` by the reported velocities, nullopt outside the
  // history.
  std::optional<kinematics::JointVector> joint_change(int64_t from_ns, int64_t to_ns) const;
  // camera(to)_from_camera(from): maps camera coordinates at `from_ns` into those at `to_ns`.
  std::optional<Eigen::Isometry3d> camera_motion(int64_t from_ns, int64_t to_ns) const;
  void clear() { samples_.clear(); }

 private:
  struct Sample {
    int64_t stamp_ns;
    kinematics::JointVector q, qdot;
  };
  // `field` (q or qdot) linear between the samples around `stamp_ns`, which must lie inside the
  // history and before its newest sample; nullopt across a gap.
  std::optional<kinematics::JointVector> between_samples(
      int64_t stamp_ns, kinematics::JointVector Sample::*field) const;

  kinematics::ArmModel arm_;
  Eigen::Isometry3d flange_from_camera_;
  JointMotionConfig config_;
  std::deque<Sample> samples_;
};

}  // namespace vigor::edge_tracker
