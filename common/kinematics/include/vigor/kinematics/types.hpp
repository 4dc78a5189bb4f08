#pragma once
// Fixed-size types of a 6-joint arm. Twists are (v, w), translation first, as the paper's eq. 6.

#include <Eigen/Core>

namespace vigor::kinematics {

constexpr int kJointCount = 6;

using JointVector = Eigen::Matrix<double, kJointCount, 1>;  // rad, rad/s or rad/s^2
using Twist = Eigen::Matrix<double, 6, 1>;                  // (v, w): m/s, rad/s
using Jacobian = Eigen::Matrix<double, 6, kJointCount>;     // twist = J qdot

struct JointLimits {
  JointVector lower;      // rad
  JointVector upper;      // rad
  JointVector max_speed;  // rad/s, > 0
};

// True when every entry is finite.
inline bool all_finite(const JointVector& v) { return v.allFinite(); }

}  // namespace vigor::kinematics
