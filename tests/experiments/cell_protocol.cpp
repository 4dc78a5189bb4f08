#include "cell_protocol.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "vigor/geometry/se3.hpp"

namespace vigor::experiments {

namespace {

using kinematics::JointVector;
using robot_gateway::Mode;

constexpr double kDeg = std::numbers::pi / 180;

void require(CellLoop& cell, const std::string& what, double timeout_s,
             const std::function<bool()>& done) {
  if (done()) return;
  if (!cell.run_until(done, timeout_s)) {
    throw std::runtime_error("timeout after " + std::to_string(timeout_s) +
                             " s (simulated): " + what);
  }
}

}  // namespace

FlangeDifference flange_difference(const kinematics::ArmModel& arm, const JointVector& a,
                                   const JointVector& b) {
  const Eigen::Isometry3d d = arm.base_from_flange(a).inverse() * arm.base_from_flange(b);
  return {d.translation().norm() * 1e3, geometry::so3_log(d.linear()).norm() / kDeg};
}

void settle_and_teach(CellLoop& cell, double settle_s) {
  require(cell, "edge_tracker TRACKING", 30, [&] { return cell.tracking(); });
  cell.run_for(settle_s);
  if (!cell.tracking()) throw std::runtime_error("the tracker lost the part while settling");
  if (const std::string refusal = cell.teach(); !refusal.empty()) {
    throw std::runtime_error("TEACH refused: " + refusal);
  }
}

void move_to(CellLoop& cell, const JointVector& q) {
  const robot_gateway::Outcome o = cell.gateway().move_to(q);
  if (!o.accepted()) throw std::runtime_error("MOVE_TO refused: " + o.reason);
  require(cell, "move-to finished", 60, [&] {
    const Mode m = cell.gateway().status().mode;
    if (m == Mode::kFault) {
      throw std::runtime_error("the robot stopped during move-to: " +
                               cell.gateway().status().stop_reason);
    }
    return m == Mode::kDisarmed;
  });
  require(cell, "edge_tracker TRACKING at the start", 10, [&] { return cell.tracking(); });
}

HomingResult home(CellLoop& cell, const HomingOptions& options) {
  HomingResult r;
  const double t0 = cell.now_s();
  const robot_gateway::Outcome o = cell.gateway().arm();
  if (!o.accepted()) throw std::runtime_error("ARM refused: " + o.reason);
  double converged_since = -1;
  bool faulted = false;
  r.converged = cell.run_until(
      [&] {
        if (cell.gateway().status().mode == Mode::kFault) {
          faulted = true;
          return true;
        }
        if (!cell.servo_converged()) {
          converged_since = -1;
        } else if (converged_since < 0) {
          converged_since = cell.now_s();
        }
        return converged_since >= 0 && cell.now_s() - converged_since >= options.converged_hold_s;
      },
      options.timeout_s);
  r.converged = r.converged && !faulted;
  r.seconds = cell.now_s() - t0;
  if (r.converged && options.extra_servo_s > 0) {
    cell.run_until([&] { return cell.gateway().status().mode == Mode::kFault; },
                   options.extra_servo_s);
  }
  if (cell.gateway().status().mode == Mode::kFault) {
    r.converged = false;
    r.stop_reason = cell.gateway().status().stop_reason;
  }
  cell.gateway().disarm();
  cell.run_for(options.rest_s);
  r.true_joints = cell.true_joints();
  r.measured_joints = cell.gateway().joint_state().position;
  r.base_from_flange = cell.base_from_flange();
  r.base_from_camera = cell.base_from_camera();
  return r;
}

nlohmann::json run_demo(CellLoop& cell, const std::vector<double>& offset_deg, double settle_s) {
  if (offset_deg.size() != 6) throw std::invalid_argument("run_demo: 6 joint offsets expected");
  settle_and_teach(cell, settle_s);
  // The demo reads the gateway's (measured) joints at teaching and at the end.
  const JointVector q_target = cell.gateway().joint_state().position;
  JointVector q_start = q_target;
  for (int i = 0; i < 6; ++i) q_start(i) += offset_deg[static_cast<size_t>(i)] * kDeg;
  const FlangeDifference away = flange_difference(cell.arm(), q_target, q_start);
  move_to(cell, q_start);
  const HomingResult h = home(cell, HomingOptions{});
  const FlangeDifference final_error = flange_difference(cell.arm(), q_target, h.measured_joints);
  return {{"experiment", "eye_in_hand_demo"}, {"in_process", true},
          {"converged", h.converged},         {"seconds", h.seconds},
          {"start_offset_mm", away.mm},       {"start_offset_deg", away.deg},
          {"final_error_mm", final_error.mm}, {"final_error_deg", final_error.deg},
          {"stop_reason", h.stop_reason},     {"frames", cell.frames()},
          {"lost_frames", cell.lost_frames()}};
}

}  // namespace vigor::experiments
