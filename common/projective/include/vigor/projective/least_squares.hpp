#pragma once
// Levenberg-Marquardt on a state that lives on a manifold (unit 4-vectors, a 4x4 matrix up to
// scale): each step is taken in the state's tangent space and retracted onto it, so that no
// coordinate is ever fixed to 1 (a projective point near the plane at infinity has a last
// coordinate near 0) and the solver sees no gauge direction. The Jacobian is taken numerically:
// the problems here have at most a few hundred residuals.
#include <Eigen/Core>

namespace vigor::projective {

class LocalProblem {
 public:
  virtual ~LocalProblem() = default;
  virtual int tangent_dimension() const = 0;
  virtual int residual_count() const = 0;
  // The residuals (pixels) at the current state moved by `step` in its tangent space.
  virtual Eigen::VectorXd residuals(const Eigen::VectorXd& step) const = 0;
  // Moves the current state by `step` for good.
  virtual void apply(const Eigen::VectorXd& step) = 0;
};

struct SolveOptions {
  int max_iterations = 100;
  double relative_decrease = 1e-12;  // stop when the cost falls by less than this fraction
  double step_tolerance = 1e-12;     // ... or the step's norm is below this
};

struct SolveSummary {
  int iterations = 0;
  double initial_rms = 0, final_rms = 0;  // root mean square residual
  Eigen::MatrixXd jacobian;               // at the solution (residuals x tangent dimension)
  Eigen::VectorXd residuals;              // at the solution
};

SolveSummary solve_levenberg_marquardt(LocalProblem& problem, const SolveOptions& options = {});

// The unbiased residual variance of a solution, sigma^2 = |r|^2 / (m - p) (p = tangent
// dimension), floored at floor_sigma^2 so that a perfect fit never claims zero uncertainty.
double residual_variance(const SolveSummary& summary, double floor_sigma);

}  // namespace vigor::projective
