#include "vigor/tracking/pose_solver.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include <vigor/tracking/motion_field.hpp>

namespace vigor::tracking {

struct PoseSolver::Linearisation {
  Eigen::MatrixXd rows;            // one row a_i per measurement (zero if unusable)
  std::vector<double> residuals;   // r_i
  std::vector<int> chosen;         // hypothesis index, -1 if unusable
  std::vector<double> active_residuals;
};

PoseSolver::PoseSolver(PoseSolverConfig config) : config_(config) {
  if (config_.max_iterations < 1 || !(config_.min_sigma_px > 0) || !(config_.tukey_c > 0) ||
      !(config_.max_rotation_step_rad > 0) || !(config_.intrinsics_prior_px > 0)) {
    throw std::invalid_argument("PoseSolver: iterations >= 1 and positive scales expected");
  }
}

PoseSolver::Linearisation PoseSolver::linearise(const std::vector<Measurement>& measurements,
                                                const Eigen::Isometry3d& camera_from_object,
                                                const geometry::CameraModel& camera) const {
  const int n = config_.estimate_intrinsics ? 10 : 6;
  Linearisation lin;
  lin.rows = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(measurements.size()), n);
  lin.residuals.assign(measurements.size(), 0.0);
  lin.chosen.assign(measurements.size(), -1);
  for (size_t i = 0; i < measurements.size(); ++i) {
    const Measurement& m = measurements[i];
    if (m.hypotheses.empty()) continue;
    NodeProjection projection;
    if (!project_node(camera, camera_from_object, m.node.point_object, m.node.direction_object,
                      projection)) {
      continue;
    }
    // Hypothesis h found the image edge at m_h = p_0 + d_h n_0 (on the sampling-time normal);
    // its distance to the model edge at the current pose, along that edge's normal n_k.
    auto residual_of = [&](const EdgeHypothesis& h) {
      const Eigen::Vector2d found = m.node.pixel + h.offset * m.node.normal;
      return projection.normal.dot(found - projection.pixel);
    };
    int best = 0;
    for (size_t h = 1; h < m.hypotheses.size(); ++h) {
      if (std::abs(residual_of(m.hypotheses[h])) < std::abs(residual_of(m.hypotheses[best]))) {
        best = static_cast<int>(h);
      }
    }
    const auto row = static_cast<Eigen::Index>(i);
    lin.rows.row(row).head<6>() = projection.normal.transpose() * projection.L;  // L_i . n
    if (config_.estimate_intrinsics) {
      Matrix24d Lk;
      if (!intrinsics_motion_fields(camera, camera_from_object * m.node.point_object, Lk)) continue;
      lin.rows.row(row).tail<4>() = projection.normal.transpose() * Lk;
    }
    lin.chosen[i] = best;
    lin.residuals[i] = residual_of(m.hypotheses[best]);
    lin.active_residuals.push_back(lin.residuals[i]);
  }
  return lin;
}

PoseSolution PoseSolver::solve(const std::vector<Measurement>& measurements,
                               const Eigen::Isometry3d& camera_from_object,
                               const geometry::CameraModel& camera) const {
  const int n = config_.estimate_intrinsics ? 10 : 6;
  PoseSolution out;
  out.camera_from_object = camera_from_object;
  out.intrinsics = camera.intrinsics();
  geometry::CameraModel current_camera = camera;

  bool converged = false;
  for (int iteration = 0;; ++iteration) {
    const Linearisation lin = linearise(measurements, out.camera_from_object, current_camera);
    if (static_cast<int>(lin.active_residuals.size()) <= n) {
      out.failure = "only " + std::to_string(lin.active_residuals.size()) +
                    " nodes with an edge found (need more than " + std::to_string(n) + ")";
      return out;
    }
    // Robust weights (Tukey) from the current residuals.
    out.sigma_px = robust_sigma(lin.active_residuals, config_.min_sigma_px);
    const double c = config_.tukey_c * out.sigma_px;
    out.weights.assign(measurements.size(), 0.0);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
    Eigen::VectorXd O = Eigen::VectorXd::Zero(n);
    double weight_sum = 0, weighted_square_sum = 0;
    for (size_t i = 0; i < measurements.size(); ++i) {
      if (lin.chosen[i] < 0) continue;
      const double w = tukey_weight(lin.residuals[i], c);
      out.weights[i] = w;
      const Eigen::VectorXd a = lin.rows.row(static_cast<Eigen::Index>(i)).transpose();
      C.noalias() += w * a * a.transpose();  // eq. 10
      O.noalias() += w * lin.residuals[i] * a;  // eq. 9
      weight_sum += w;
      weighted_square_sum += w * lin.residuals[i] * lin.residuals[i];
    }
    out.chosen = lin.chosen;
    out.residuals = lin.residuals;
    out.weight_sum = weight_sum;
    out.residual_rms_px = weight_sum > 0 ? std::sqrt(weighted_square_sum / weight_sum) : 0.0;
    if (config_.estimate_intrinsics) {
      // MAP: + (sigma / prior)^2 |k - k_mean|^2, linearised around the current k.
      const geometry::CameraIntrinsics& mean =
          config_.intrinsics_prior_mean ? *config_.intrinsics_prior_mean : camera.intrinsics();
      const double ratio = out.sigma_px / config_.intrinsics_prior_px;
      const double information = ratio * ratio;
      const Eigen::Vector4d offset(mean.fx - out.intrinsics.fx, mean.fy - out.intrinsics.fy,
                                   mean.cx - out.intrinsics.cx, mean.cy - out.intrinsics.cy);
      C.diagonal().tail<4>().array() += information;
      O.tail<4>() += information * offset;
    }

    // Degenerate geometry (e.g. one straight edge) leaves C singular: test the scaled matrix.
    const Eigen::VectorXd scale = C.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::MatrixXd C_scaled = scale.asDiagonal() * C * scale.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(C_scaled, Eigen::EigenvaluesOnly);
    const double min_eigen = eigen.eigenvalues()(0), max_eigen = eigen.eigenvalues()(n - 1);
    if (!(weight_sum > n) || !(min_eigen > 1e-10 * max_eigen)) {
      out.failure = "degenerate geometry: the matched edges do not constrain all " +
                    std::to_string(n) + " parameters";
      return out;
    }
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(C);

    if (converged || iteration == config_.max_iterations) {
      // Final statistics at the final estimate: covariance = sigma^2 C^-1.
      const double dof = std::max(weight_sum - n, 1.0);
      const double variance = weighted_square_sum / dof;
      const Eigen::MatrixXd inverse = ldlt.solve(Eigen::MatrixXd::Identity(n, n));
      out.covariance = variance * inverse.topLeftCorner<6, 6>();
      out.valid = out.covariance.allFinite() && geometry::is_finite(out.camera_from_object);
      if (!out.valid) out.failure = "non-finite pose or covariance";
      return out;
    }

    Eigen::VectorXd alpha = ldlt.solve(O);  // eq. 11
    if (!alpha.allFinite()) {
      out.failure = "normal equations gave a non-finite step";
      return out;
    }
    const double rotation = alpha.segment<3>(3).norm();
    if (rotation > config_.max_rotation_step_rad) alpha *= config_.max_rotation_step_rad / rotation;
    out.camera_from_object =
        out.camera_from_object * geometry::se3_exp(geometry::Vector6d(alpha.head<6>()));  // eq. 12
    out.camera_from_object.linear() =
        Eigen::Quaterniond(out.camera_from_object.linear()).normalized().toRotationMatrix();
    if (config_.estimate_intrinsics) {
      out.intrinsics = with_intrinsics_step(out.intrinsics, alpha.tail<4>());
      if (!(out.intrinsics.fx > 0 && out.intrinsics.fy > 0)) {
        out.failure = "intrinsics estimation diverged (focal length <= 0)";
        return out;
      }
      current_camera = geometry::CameraModel(out.intrinsics);
    }
    ++out.iterations;
    // A converged step ends the loop after one more linearisation, for the statistics.
    converged = alpha.head<6>().norm() < config_.convergence_step;
  }
}

}  // namespace vigor::tracking
