#pragma once
// A serial 6-R arm described by a modified Denavit-Hartenberg table (Craig 1989), evaluated by
// Orocos KDL. Joint values are the CONTROLLER's (the vendor's zero), not the DH thetas:
//
//   theta_i = q_i + zero_offset_i
//
// base_from_flange(q) = prod_i [ Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i) ] Tz(flange).
//
// KDL pitfall handled here: a KDL Segment is joint-then-tip (pose = Rz(q) * f_tip), so the tip of
// segment i carries Tz(d_i) then the NEXT row's Rx(alpha_i) Tx(a_i); the first row's
// Rx(alpha_0) Tx(a_0) becomes a fixed segment in front. Feeding row i to segment i as
// Frame::DH_Craig1989(row i) would be off by one row. Second pitfall: KDL::Segment's constructor
// stores joint.pose(0)^-1 * f_tip, so a joint offset is silently cancelled unless the tip frame
// given to it is pre-multiplied by joint.pose(0) (tests/robot/test_kinematics.cpp catches both).
//
// Not thread-safe (the KDL solvers keep scratch space): give each thread its own copy.

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <optional>
#include <string>

#include "vigor/kinematics/types.hpp"

namespace KDL {
class Chain;
}

namespace vigor::kinematics {

// One row of the modified DH table, Craig's notation: the link from frame i-1 to frame i.
struct ModifiedDhRow {
  double alpha_prev;   // alpha_{i-1}, rad: twist about x_{i-1}
  double a_prev;       // a_{i-1}, m: length along x_{i-1}
  double d;            // d_i, m: offset along z_i
  double zero_offset;  // theta_i - q_i, rad: DH theta at the controller's zero
};

struct ArmDescription {
  std::string name;
  std::array<ModifiedDhRow, kJointCount> rows;
  double flange_offset = 0;  // m along z_6 from the wrist centre frame to the mounting flange
  JointLimits limits;
};

class ArmModel {
 public:
  // Throws std::invalid_argument if a number is not finite or a limit range is empty.
  explicit ArmModel(ArmDescription description);
  ArmModel(const ArmModel& other);
  ArmModel& operator=(const ArmModel& other);
  ArmModel(ArmModel&&) noexcept;
  ArmModel& operator=(ArmModel&&) noexcept;
  ~ArmModel();

  const ArmDescription& description() const { return description_; }
  const JointLimits& limits() const { return description_.limits; }

  // Forward kinematics: maps flange coordinates into base coordinates.
  Eigen::Isometry3d base_from_flange(const JointVector& q) const;

  // Geometric Jacobian at the flange origin, twists expressed in the base frame:
  // (v_flange_origin, w) in base coordinates = J qdot. (KDL's ChainJntToJacSolver.)
  Jacobian jacobian_base(const JointVector& q) const;
  // Body Jacobian: the flange's twist expressed in the flange frame,
  // J_flange = diag(R^T, R^T) J_base with R the rotation of base_from_flange(q).
  Jacobian jacobian_flange(const JointVector& q) const;

  // Inverse kinematics by KDL's Levenberg-Marquardt solver (ChainIkSolverPos_LMA) from `seed`:
  // the joints nearest the seed's branch that put the flange at `target` within 0.1 mm and
  // 1e-4 rad, nullopt when it does not converge there (out of reach, or a far branch). Joint
  // limits are not applied: check within_limits() on the answer.
  std::optional<JointVector> inverse_kinematics(const Eigen::Isometry3d& target,
                                                const JointVector& seed) const;

  // True when lower <= q <= upper for every joint.
  bool within_limits(const JointVector& q) const;

  // The KDL chain (joint i of the chain is controller joint i, offsets included), for KDL's
  // own solvers.
  const KDL::Chain& kdl_chain() const;

 private:
  struct Kdl;
  ArmDescription description_;
  std::unique_ptr<Kdl> kdl_;
};

// sigma_max / sigma_min of J (infinity when sigma_min is 0). The same for the base and flange
// Jacobians (they differ by a rotation), but it depends on the reference point and on the units
// (metres against radians): thresholds tuned for one arm do not carry over to another.
double condition_number(const Jacobian& J);

}  // namespace vigor::kinematics
