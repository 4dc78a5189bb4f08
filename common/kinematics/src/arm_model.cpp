#include "vigor/kinematics/arm_model.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <limits>
#include <stdexcept>

namespace vigor::kinematics {

namespace {

KDL::Frame rot_x(double alpha) { return KDL::Frame(KDL::Rotation::RotX(alpha)); }
KDL::Frame trans(double x, double y, double z) { return KDL::Frame(KDL::Vector(x, y, z)); }

// See the header: segment i is Rz(q_i + offset_i) followed by Tz(d_i) and the next row's
// Rx(alpha_i) Tx(a_i) (the flange offset after the last joint).
KDL::Chain build_chain(const ArmDescription& arm) {
  KDL::Chain chain;
  const auto& first = arm.rows[0];
  chain.addSegment(KDL::Segment("base", KDL::Joint(KDL::Joint::Fixed),
                                rot_x(first.alpha_prev) * trans(first.a_prev, 0, 0)));
  for (int i = 0; i < kJointCount; ++i) {
    const auto& row = arm.rows[i];
    KDL::Frame tip = trans(0, 0, row.d);
    if (i + 1 < kJointCount) {
      const auto& next = arm.rows[i + 1];
      tip = tip * rot_x(next.alpha_prev) * trans(next.a_prev, 0, 0);
    } else {
      tip = tip * trans(0, 0, arm.flange_offset);
    }
    // KDL's Segment constructor stores joint.pose(0)^-1 * f_tip (it takes the tip frame "as seen
    // with the joint at zero"), which would cancel the joint offset: pre-multiply to keep it.
    const KDL::Joint joint("joint" + std::to_string(i + 1), KDL::Joint::RotZ, 1.0, row.zero_offset);
    chain.addSegment(KDL::Segment("link" + std::to_string(i + 1), joint, joint.pose(0.0) * tip));
  }
  return chain;
}

void validate(const ArmDescription& arm) {
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("arm '" + arm.name + "': " + what);
  };
  for (int i = 0; i < kJointCount; ++i) {
    const auto& r = arm.rows[i];
    const std::string row = "DH row " + std::to_string(i + 1);
    check(std::isfinite(r.alpha_prev) && std::isfinite(r.a_prev) && std::isfinite(r.d) &&
              std::isfinite(r.zero_offset),
          row + " has a value that is not finite");
    check(arm.limits.lower[i] < arm.limits.upper[i],
          "joint " + std::to_string(i + 1) + " lower limit must be below its upper limit");
    check(arm.limits.max_speed[i] > 0 && std::isfinite(arm.limits.max_speed[i]),
          "joint " + std::to_string(i + 1) + " maximum speed must be positive and finite");
  }
  check(std::isfinite(arm.flange_offset), "flange offset is not finite");
}

// The solvers take a KDL::JntArray, a heap-allocated vector: one per thread, reused, so that the
// gateway's real-time thread does not allocate for every cycle's kinematics.
const KDL::JntArray& to_kdl(const JointVector& q) {
  thread_local KDL::JntArray out(kJointCount);
  out.data = q;
  return out;
}

}  // namespace

struct ArmModel::Kdl {
  explicit Kdl(const ArmDescription& arm)
      : chain(build_chain(arm)), fk(chain), jacobian(chain), scratch(kJointCount) {}
  KDL::Chain chain;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jacobian;
  KDL::Jacobian scratch;
};

ArmModel::ArmModel(ArmDescription description) : description_(std::move(description)) {
  validate(description_);
  kdl_ = std::make_unique<Kdl>(description_);
}

ArmModel::ArmModel(const ArmModel& other) : ArmModel(other.description_) {}
ArmModel& ArmModel::operator=(const ArmModel& other) {
  if (this != &other) *this = ArmModel(other.description_);
  return *this;
}
ArmModel::ArmModel(ArmModel&&) noexcept = default;
ArmModel& ArmModel::operator=(ArmModel&&) noexcept = default;
ArmModel::~ArmModel() = default;

Eigen::Isometry3d ArmModel::base_from_flange(const JointVector& q) const {
  KDL::Frame f;
  if (kdl_->fk.JntToCart(to_kdl(q), f) < 0) {
    throw std::runtime_error("arm '" + description_.name + "': KDL forward kinematics failed");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = f.M(r, c);
    T.translation()(r) = f.p(r);
  }
  return T;
}

Jacobian ArmModel::jacobian_base(const JointVector& q) const {
  if (kdl_->jacobian.JntToJac(to_kdl(q), kdl_->scratch) < 0) {
    throw std::runtime_error("arm '" + description_.name + "': KDL Jacobian failed");
  }
  return kdl_->scratch.data;  // rows (vx vy vz wx wy wz), as our twists
}

Jacobian ArmModel::jacobian_flange(const JointVector& q) const {
  const Eigen::Matrix3d Rt = base_from_flange(q).linear().transpose();
  Jacobian J = jacobian_base(q);
  J.topRows<3>() = Rt * J.topRows<3>();
  J.bottomRows<3>() = Rt * J.bottomRows<3>();
  return J;
}

std::optional<JointVector> ArmModel::inverse_kinematics(const Eigen::Isometry3d& target,
                                                        const JointVector& seed) const {
  KDL::ChainIkSolverPos_LMA solver(kdl_->chain, 1e-6, 500);
  KDL::Frame f;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) f.M(r, c) = target.linear()(r, c);
    f.p(r) = target.translation()(r);
  }
  KDL::JntArray q_out(kJointCount);
  solver.CartToJnt(to_kdl(seed), f, q_out);
  const JointVector q = q_out.data;
  if (!q.allFinite()) return std::nullopt;
  // The solver's own return code is weak (it reports success on its iteration limit too): the
  // answer is judged by where it puts the flange.
  const Eigen::Isometry3d reached = base_from_flange(q);
  const double position = (reached.translation() - target.translation()).norm();
  const double angle = Eigen::AngleAxisd(reached.linear().transpose() * target.linear()).angle();
  if (position > 1e-4 || angle > 1e-4) return std::nullopt;
  return q;
}

const KDL::Chain& ArmModel::kdl_chain() const { return kdl_->chain; }

bool ArmModel::within_limits(const JointVector& q) const {
  return (q.array() >= description_.limits.lower.array()).all() &&
         (q.array() <= description_.limits.upper.array()).all();
}

double condition_number(const Jacobian& J) {
  const Eigen::JacobiSVD<Jacobian> svd(J);
  const auto& s = svd.singularValues();
  const double smin = s(s.size() - 1);
  if (!(smin > 0)) return std::numeric_limits<double>::infinity();
  return s(0) / smin;
}

}  // namespace vigor::kinematics
