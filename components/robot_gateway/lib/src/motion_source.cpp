#include "vigor/robot_gateway/motion_source.hpp"

#include <algorithm>

namespace vigor::robot_gateway {

namespace {
constexpr double kLookahead = 0.02;  // s, to tell whether a motion nears a singularity
}  // namespace

double twist_scale(const Twist& t, double max_linear, double max_angular) {
  const double v = t.head<3>().norm(), w = t.tail<3>().norm();
  double s = 1.0;
  if (v > max_linear) s = std::min(s, max_linear / v);
  if (w > max_angular) s = std::min(s, max_angular / w);
  return s;
}

MotionDemand cartesian_demand(const ScrewMapper& mapper, const JointVector& q,
                              const DlsSolution& solution) {
  MotionDemand d;
  d.qdot = solution.qdot;
  d.cartesian = true;
  d.condition_now = solution.condition;
  d.condition_ahead = mapper.condition(q + solution.qdot * kLookahead);
  return d;
}

}  // namespace vigor::robot_gateway
