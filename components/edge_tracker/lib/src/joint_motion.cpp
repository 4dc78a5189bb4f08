#include "vigor/edge_tracker/joint_motion.hpp"

#include <algorithm>
#include <stdexcept>

#include "vigor/geometry/se3.hpp"

namespace vigor::edge_tracker {

JointMotion::JointMotion(kinematics::ArmModel arm, const Eigen::Isometry3d& camera_from_flange,
                         JointMotionConfig config)
    : arm_(std::move(arm)), config_(config) {
  if (!geometry::is_finite(camera_from_flange)) {
    throw std::invalid_argument("JointMotion: the hand-eye mount is not a finite rigid transform");
  }
  if (config_.history_ns <= 0 || config_.max_extrapolation_ns <= 0 || config_.max_gap_ns <= 0) {
    throw std::invalid_argument("JointMotion: durations must be positive");
  }
  flange_from_camera_ = camera_from_flange.inverse();
}

bool JointMotion::observe(int64_t stamp_ns, const kinematics::JointVector& q,
                          const kinematics::JointVector& qdot) {
  if (!q.allFinite() || !qdot.allFinite()) return false;
  if (!samples_.empty() && stamp_ns <= samples_.back().stamp_ns) return false;
  samples_.push_back({stamp_ns, q, qdot});
  while (samples_.size() > 2 && samples_.front().stamp_ns < stamp_ns - config_.history_ns) {
    samples_.pop_front();
  }
  return true;
}

std::optional<kinematics::JointVector> JointMotion::between_samples(
    int64_t stamp_ns, kinematics::JointVector Sample::*field) const {
  // The first sample after `stamp_ns`; the one before it exists (callers check the range).
  const auto after = std::upper_bound(samples_.begin(), samples_.end(), stamp_ns,
                                      [](int64_t t, const Sample& s) { return t < s.stamp_ns; });
  const Sample& b = *after;
  const Sample& a = *(after - 1);
  if (b.stamp_ns - a.stamp_ns > config_.max_gap_ns) return std::nullopt;
  const double s = static_cast<double>(stamp_ns - a.stamp_ns) / (b.stamp_ns - a.stamp_ns);
  return kinematics::JointVector(a.*field + s * (b.*field - a.*field));
}

std::optional<kinematics::JointVector> JointMotion::joints_at(int64_t stamp_ns) const {
  if (samples_.empty() || stamp_ns < samples_.front().stamp_ns) return std::nullopt;
  const Sample& newest = samples_.back();
  if (stamp_ns >= newest.stamp_ns) {
    if (stamp_ns - newest.stamp_ns > config_.max_extrapolation_ns) return std::nullopt;
    return kinematics::JointVector(newest.q + newest.qdot * ((stamp_ns - newest.stamp_ns) * 1e-9));
  }
  return between_samples(stamp_ns, &Sample::q);
}

std::optional<kinematics::JointVector> JointMotion::joint_change(int64_t from_ns,
                                                                 int64_t to_ns) const {
  if (samples_.empty()) return std::nullopt;
  const int64_t lo = std::min(from_ns, to_ns), hi = std::max(from_ns, to_ns);
  if (lo < samples_.front().stamp_ns ||
      hi - samples_.back().stamp_ns > config_.max_extrapolation_ns)
    return std::nullopt;
  // Velocity at t: linear between samples, the last one held after the newest.
  auto velocity_at = [&](int64_t t) -> std::optional<kinematics::JointVector> {
    if (t >= samples_.back().stamp_ns) return samples_.back().qdot;
    return between_samples(t, &Sample::qdot);
  };
  // Trapezoids between lo, every sample stamp inside (lo, hi), and hi.
  kinematics::JointVector change = kinematics::JointVector::Zero();
  int64_t t = lo;
  auto v = velocity_at(t);
  if (!v) return std::nullopt;
  auto next = std::upper_bound(samples_.begin(), samples_.end(), lo,
                               [](int64_t x, const Sample& s) { return x < s.stamp_ns; });
  while (t < hi) {
    const int64_t t_next = next != samples_.end() && next->stamp_ns < hi ? next->stamp_ns : hi;
    const auto v_next = velocity_at(t_next);
    if (!v_next) return std::nullopt;
    change += 0.5 * (*v + *v_next) * ((t_next - t) * 1e-9);
    t = t_next;
    v = v_next;
    if (next != samples_.end() && next->stamp_ns <= t) ++next;
  }
  return kinematics::JointVector(from_ns <= to_ns ? change : kinematics::JointVector(-change));
}

std::optional<Eigen::Isometry3d> JointMotion::camera_motion(int64_t from_ns, int64_t to_ns) const {
  const auto q_from = joints_at(from_ns);
  const auto change = joint_change(from_ns, to_ns);
  if (!q_from || !change) return std::nullopt;
  const kinematics::JointVector q_to = *q_from + *change;
  const Eigen::Isometry3d base_from_camera_from =
      arm_.base_from_flange(*q_from) * flange_from_camera_;
  const Eigen::Isometry3d base_from_camera_to = arm_.base_from_flange(q_to) * flange_from_camera_;
  return base_from_camera_to.inverse() * base_from_camera_from;
}

}  // namespace vigor::edge_tracker
