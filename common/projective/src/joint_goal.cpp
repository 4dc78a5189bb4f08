#include "vigor/projective/joint_goal.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "vigor/projective/least_squares.hpp"

namespace vigor::projective {
namespace {

using Vec12 = Eigen::Matrix<double, 12, 1>;
using Vec16 = Eigen::Matrix<double, 16, 1>;

// The state: [ref right camera (11) | cur right camera (11) | H (15) | targets | taught | current]
// in tangent coordinates, 3 per point.
class JointProblem : public LocalProblem {
 public:
  explicit JointProblem(const JointInput& in) : in_(in) {
    ref_right_ = in.reference.right;
    cur_right_ = in.current.right;
    H_ = in.H / in.H.norm();
    for (const auto& t : in.targets) X_.push_back(t.X.normalized());
    for (const auto& [id, p] : in.taught) {
      taught_ids_.push_back(id);
      Y_.push_back(p.X.normalized());
    }
    for (const auto& p : in.current_effector) Z_.push_back(p.X.normalized());
    rebase();
  }

  int tangent_dimension() const override {
    return 37 + 3 * static_cast<int>(X_.size() + Y_.size() + Z_.size());
  }
  int residual_count() const override {
    return static_cast<int>(8 * X_.size() + 4 * Y_.size() + 4 * Z_.size());
  }

  Eigen::VectorXd residuals(const Eigen::VectorXd& step) const override {
    const State s = at(step);
    Eigen::VectorXd r(residual_count());
    Eigen::Index k = 0;
    auto put = [&](const Eigen::Vector2d& v) {
      r.segment<2>(k) = v;
      k += 2;
    };
    for (std::size_t i = 0; i < X_.size(); ++i) {
      const JointTarget& t = in_.targets[i];
      const Eigen::Vector4d HX = s.H * s.X[i];
      put(project(in_.reference.left, s.X[i]) - t.ref_left);
      put(project(s.ref_right, s.X[i]) - t.ref_right);
      put(project(in_.current.left, HX) - t.cur_left);
      put(project(s.cur_right, HX) - t.cur_right);
    }
    for (std::size_t j = 0; j < Y_.size(); ++j) {
      const JointPoint& p = in_.taught.at(taught_ids_[j]);
      put(project(in_.reference.left, s.Y[j]) - p.x_left);
      put(project(s.ref_right, s.Y[j]) - p.x_right);
    }
    for (std::size_t j = 0; j < Z_.size(); ++j) {
      const JointPoint& p = in_.current_effector[j];
      put(project(in_.current.left, s.Z[j]) - p.x_left);
      put(project(s.cur_right, s.Z[j]) - p.x_right);
    }
    return r;
  }

  void apply(const Eigen::VectorXd& step) override {
    const State s = at(step);
    ref_right_ = s.ref_right;
    cur_right_ = s.cur_right;
    H_ = s.H;
    X_ = s.X;
    Y_ = s.Y;
    Z_ = s.Z;
    rebase();
  }

  // The goal point of taught patch j in current camera c (0 left, 1 right) at `step`.
  Eigen::Vector2d goal(std::size_t j, std::size_t c, const Eigen::VectorXd& step) const {
    const State s = at(step);
    return project(c == 0 ? in_.current.left : s.cur_right, s.H * s.Y[j]);
  }
  const std::vector<std::uint32_t>& taught_ids() const { return taught_ids_; }
  const Eigen::Matrix4d& H() const { return H_; }

 private:
  struct State {
    Matrix34 ref_right, cur_right;
    Eigen::Matrix4d H;
    std::vector<Eigen::Vector4d> X, Y, Z;
  };

  static Matrix34 camera(const Matrix34& P, const Eigen::MatrixXd& B, const Eigen::VectorXd& d) {
    const Eigen::VectorXd v = retract(Eigen::Map<const Vec12>(P.data()), B, d);
    return Eigen::Map<const Matrix34>(v.data());
  }

  State at(const Eigen::VectorXd& step) const {
    State s;
    s.ref_right = camera(ref_right_, B_ref_, step.segment(0, 11));
    s.cur_right = camera(cur_right_, B_cur_, step.segment(11, 11));
    const Eigen::VectorXd h =
        retract(Eigen::Map<const Vec16>(H_.data()), B_H_, step.segment(22, 15));
    s.H = Eigen::Map<const Eigen::Matrix4d>(h.data());
    Eigen::Index o = 37;
    auto points = [&](const std::vector<Eigen::Vector4d>& P, const std::vector<Eigen::MatrixXd>& B,
                      std::vector<Eigen::Vector4d>& out) {
      for (std::size_t i = 0; i < P.size(); ++i, o += 3)
        out.push_back(retract(P[i], B[i], step.segment(o, 3)));
    };
    points(X_, B_X_, s.X);
    points(Y_, B_Y_, s.Y);
    points(Z_, B_Z_, s.Z);
    return s;
  }

  void rebase() {
    B_ref_ = tangent_basis(Eigen::Map<const Vec12>(ref_right_.data()));
    B_cur_ = tangent_basis(Eigen::Map<const Vec12>(cur_right_.data()));
    B_H_ = tangent_basis(Eigen::Map<const Vec16>(H_.data()));
    auto bases = [](const std::vector<Eigen::Vector4d>& P, std::vector<Eigen::MatrixXd>& B) {
      B.clear();
      for (const auto& X : P) B.push_back(tangent_basis(X));
    };
    bases(X_, B_X_);
    bases(Y_, B_Y_);
    bases(Z_, B_Z_);
  }

  const JointInput& in_;
  Matrix34 ref_right_, cur_right_;
  Eigen::Matrix4d H_;
  std::vector<Eigen::Vector4d> X_, Y_, Z_;
  std::vector<std::uint32_t> taught_ids_;
  Eigen::MatrixXd B_ref_, B_cur_, B_H_;
  std::vector<Eigen::MatrixXd> B_X_, B_Y_, B_Z_;
};

}  // namespace

JointGoal refine_goal_jointly(const JointInput& input) {
  JointProblem problem(input);
  const SolveSummary s = solve_levenberg_marquardt(problem);
  JointGoal out;
  out.H = problem.H() / problem.H().norm();
  out.rms_px = s.final_rms;
  // Each frame keeps 4 gauge directions (the projective maps fixing its left camera); they carry
  // no information, so they count neither as parameters nor in the covariance.
  const double p = static_cast<double>(problem.tangent_dimension()) - 8.0;
  const double dof = std::max(1.0, static_cast<double>(problem.residual_count()) - p);
  const double variance =
      std::max(s.residuals.squaredNorm() / dof, input.floor_sigma_px * input.floor_sigma_px);
  out.sigma_px = std::sqrt(variance);
  // The pseudo-inverse of J^T J without the 8 gauge directions (its 8 smallest eigenvalues, 0
  // but for rounding): whatever else is weakly determined stays, and shows in the sigma.
  const Eigen::MatrixXd JtJ = s.jacobian.transpose() * s.jacobian;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(JtJ);
  Eigen::VectorXd inverse = Eigen::VectorXd::Zero(JtJ.rows());
  for (Eigen::Index i = 8; i < JtJ.rows(); ++i) {  // ascending order
    const double l = eig.eigenvalues()(i);
    if (l > 0) inverse(i) = 1.0 / l;
  }
  const Eigen::MatrixXd covariance =
      variance * eig.eigenvectors() * inverse.asDiagonal() * eig.eigenvectors().transpose();
  const int dim = problem.tangent_dimension();
  for (std::size_t j = 0; j < problem.taught_ids().size(); ++j) {
    for (std::size_t c = 0; c < 2; ++c) {
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(dim);
      GoalPoint g;
      g.pixel = problem.goal(j, c, zero);
      g.valid = g.pixel.allFinite();
      if (!g.valid) continue;
      Eigen::MatrixXd J(2, dim);
      Eigen::VectorXd step = zero;
      constexpr double h = 1e-6;
      for (int k = 0; k < dim; ++k) {
        step(k) = h;
        const Eigen::Vector2d plus = problem.goal(j, c, step);
        step(k) = -h;
        const Eigen::Vector2d minus = problem.goal(j, c, step);
        step(k) = 0;
        J.col(k) = (plus - minus) / (2 * h);
      }
      g.covariance = J * covariance * J.transpose();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> e2(g.covariance);
      g.sigma_px = std::sqrt(std::max(e2.eigenvalues()(1), 0.0));
      out.points[c][problem.taught_ids()[j]] = g;
    }
  }
  return out;
}

}  // namespace vigor::projective
