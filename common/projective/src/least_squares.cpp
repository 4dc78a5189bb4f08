#include "vigor/projective/least_squares.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

namespace vigor::projective {
namespace {

Eigen::MatrixXd numeric_jacobian(const LocalProblem& problem) {
  const int p = problem.tangent_dimension();
  Eigen::MatrixXd J(problem.residual_count(), p);
  Eigen::VectorXd step = Eigen::VectorXd::Zero(p);
  // Tangent coordinates are of order 1 on normalised states: one step size suits them all.
  constexpr double h = 1e-6;
  for (int k = 0; k < p; ++k) {
    step(k) = h;
    const Eigen::VectorXd plus = problem.residuals(step);
    step(k) = -h;
    const Eigen::VectorXd minus = problem.residuals(step);
    step(k) = 0;
    J.col(k) = (plus - minus) / (2 * h);
  }
  return J;
}

double rms(const Eigen::VectorXd& r) {
  return r.size() ? std::sqrt(r.squaredNorm() / static_cast<double>(r.size())) : 0.0;
}

}  // namespace

SolveSummary solve_levenberg_marquardt(LocalProblem& problem, const SolveOptions& options) {
  SolveSummary s;
  const int p = problem.tangent_dimension();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(p);
  Eigen::VectorXd r = problem.residuals(zero);
  s.initial_rms = rms(r);
  double cost = r.squaredNorm();
  double lambda = 1e-3;
  Eigen::MatrixXd J = numeric_jacobian(problem);
  for (s.iterations = 0; s.iterations < options.max_iterations; ++s.iterations) {
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    bool converged = false;
    while (lambda < 1e12) {
      Eigen::MatrixXd A = JtJ;
      // Marquardt's scaling: the damping follows each parameter's own curvature.
      A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd step = -A.ldlt().solve(g);
      if (!step.allFinite()) {
        lambda *= 10;
        continue;
      }
      const Eigen::VectorXd r_new = problem.residuals(step);
      const double cost_new = r_new.squaredNorm();
      if (std::isfinite(cost_new) && cost_new < cost) {
        problem.apply(step);
        converged = (cost - cost_new) < options.relative_decrease * cost ||
                    step.norm() < options.step_tolerance;
        r = r_new;
        cost = cost_new;
        lambda = std::max(lambda / 10, 1e-12);
        improved = true;
        break;
      }
      lambda *= 10;
    }
    if (!improved) break;
    J = numeric_jacobian(problem);
    if (converged) break;
  }
  s.final_rms = rms(r);
  s.jacobian = std::move(J);
  s.residuals = std::move(r);
  return s;
}

double residual_variance(const SolveSummary& summary, double floor_sigma) {
  const auto m = summary.residuals.size();
  const auto p = summary.jacobian.cols();
  const double dof = static_cast<double>(std::max<Eigen::Index>(m - p, 1));
  return std::max(summary.residuals.squaredNorm() / dof, floor_sigma * floor_sigma);
}

}  // namespace vigor::projective
