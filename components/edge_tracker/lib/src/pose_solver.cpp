#include "vigor/edge_tracker/pose_solver.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vigor/edge_tracker/motion_field.hpp>

namespace vigor::edge_tracker {

PoseSolver::PoseSolver(PoseSolverConfig config) : config_(config) {
  if (config_.max_iterations < 1 || !(config_.min_sigma_px > 0) || !(config_.tukey_c > 0) ||
      !(config_.max_rotation_step_rad > 0) || !(config_.intrinsics_prior_px > 0)) {
    throw std::invalid_argument("PoseSolver: iterations >= 1 and positive scales expected");
  }
}

PoseSolution PoseSolver::solve(const std::vector<Measurement>& measurements,
                               const Eigen::Isometry3d& camera_from_object,
                               const geometry::CameraModel& camera,
                               const IntrinsicsPrior* prior) const {
  if (!config_.estimate_intrinsics) {
    return solve_edges<6>(measurements, camera_from_object, camera, IntrinsicsPrior{});
  }
  if (prior) return solve_edges<10>(measurements, camera_from_object, camera, *prior);
  IntrinsicsPrior configured;
  configured.mean = intrinsics_vector(config_.intrinsics_prior_mean ? *config_.intrinsics_prior_mean
                                                                    : camera.intrinsics());
  configured.information =
      Eigen::Matrix4d::Identity() / (config_.intrinsics_prior_px * config_.intrinsics_prior_px);
  return solve_edges<10>(measurements, camera_from_object, camera, configured);
}

template <int N>
PoseSolution PoseSolver::solve_edges(const std::vector<Measurement>& measurements,
                                     const Eigen::Isometry3d& camera_from_object,
                                     const geometry::CameraModel& camera,
                                     const IntrinsicsPrior& prior) const {
  EdgeTerm<N> edges(measurements,
                    {config_.min_sigma_px, config_.tukey_c, config_.initial_min_sigma_px});
  PoseSolution out;
  if constexpr (N == 10) {
    IntrinsicsPriorTerm intrinsics_prior(prior);
    const std::array<MeasurementTerm<10>*, 2> terms = {&edges, &intrinsics_prior};
    out = solve_terms<10>(terms, camera_from_object, camera);
  } else {
    const std::array<MeasurementTerm<6>*, 1> terms = {&edges};
    out = solve_terms<6>(terms, camera_from_object, camera);
  }
  out.chosen = edges.chosen();
  out.residuals = edges.residuals();
  out.weights = edges.weights();
  out.sigma_px = edges.robust_scale_px();
  return out;
}

template <int N>
PoseSolution PoseSolver::solve_terms(std::span<MeasurementTerm<N>* const> terms,
                                     const Eigen::Isometry3d& camera_from_object,
                                     const geometry::CameraModel& camera) const {
  using VectorN = Eigen::Matrix<double, N, 1>;
  using MatrixN = Eigen::Matrix<double, N, N>;
  PoseSolution out;
  out.camera_from_object = camera_from_object;
  out.intrinsics = camera.intrinsics();
  if (terms.empty()) {
    out.failure = "no measurement terms";
    return out;
  }
  geometry::CameraModel current_camera = camera;
  for (MeasurementTerm<N>* term : terms) term->begin_solve();

  for (int iteration = 0;; ++iteration) {
    for (MeasurementTerm<N>* term : terms) {
      if (!term->linearise(out.camera_from_object, current_camera, out.failure)) return out;
    }
    const double sigma = terms.front()->robust_scale_px();
    const double pixel_variance = sigma * sigma;
    NormalEquations<N> measured;  // what this frame's measurements say
    for (const MeasurementTerm<N>* term : terms) {
      if (!term->is_prior()) term->add_to(measured, pixel_variance);
    }
    NormalEquations<N> all = measured;
    for (const MeasurementTerm<N>* term : terms) {
      if (term->is_prior()) term->add_to(all, pixel_variance);
    }
    const double weight_sum = measured.weight_sum;
    out.weight_sum = weight_sum;
    out.residual_rms_px =
        weight_sum > 0 ? std::sqrt(measured.weighted_square_sum / weight_sum) : 0.0;
    const MatrixN& C = all.C;

    // Degenerate geometry (e.g. one straight edge) leaves C singular: test the scaled matrix.
    const VectorN scale = C.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const MatrixN C_scaled = scale.asDiagonal() * C * scale.asDiagonal();
    const Eigen::SelfAdjointEigenSolver<MatrixN> eigen(C_scaled, Eigen::EigenvaluesOnly);
    const double min_eigen = eigen.eigenvalues()(0), max_eigen = eigen.eigenvalues()(N - 1);
    if (!(weight_sum > N) || !(min_eigen > 1e-10 * max_eigen)) {
      out.failure = "degenerate geometry: the matched edges do not constrain all " +
                    std::to_string(N) + " parameters";
      return out;
    }
    const Eigen::LDLT<MatrixN> ldlt(C);
    // Final statistics: covariance = sigma^2 C^-1 (and the frame's intrinsics information).
    const auto finish = [&]() -> PoseSolution {
      const double dof = std::max(weight_sum - N, 1.0);
      const double variance = measured.weighted_square_sum / dof;
      const MatrixN inverse = ldlt.solve(MatrixN::Identity());
      out.covariance = variance * inverse.template topLeftCorner<6, 6>();
      if constexpr (N == 10) {
        const MatrixN& C_measured = measured.C;
        const Eigen::Matrix<double, 6, 6> pose_block = C_measured.template topLeftCorner<6, 6>();
        const Eigen::Matrix<double, 6, 4> cross = C_measured.template topRightCorner<6, 4>();
        const Eigen::Matrix4d schur = C_measured.template bottomRightCorner<4, 4>() -
                                      cross.transpose() * pose_block.ldlt().solve(cross);
        out.intrinsics_information = schur / pixel_variance;
      }
      out.valid = out.covariance.allFinite() && out.intrinsics_information.allFinite() &&
                  geometry::is_finite(out.camera_from_object);
      if (!out.valid) out.failure = "non-finite pose or covariance";
      return std::move(out);
    };
    if (iteration == config_.max_iterations) return finish();

    VectorN alpha = ldlt.solve(all.O);  // eq. 11
    if (!alpha.allFinite()) {
      out.failure = "normal equations gave a non-finite step";
      return out;
    }
    const double rotation = alpha.template segment<3>(3).norm();
    if (rotation > config_.max_rotation_step_rad) alpha *= config_.max_rotation_step_rad / rotation;
    // alpha's translation is in the object frame: its length is how far the object moves.
    const double translation = alpha.template head<3>().norm();
    const double max_translation =
        config_.max_translation_step_fraction * out.camera_from_object.translation().norm();
    if (translation > max_translation) alpha *= max_translation / translation;
    out.camera_from_object =
        out.camera_from_object *
        geometry::se3_exp(geometry::Vector6d(alpha.template head<6>()));  // eq. 12
    out.camera_from_object.linear() =
        Eigen::Quaterniond(out.camera_from_object.linear()).normalized().toRotationMatrix();
    if constexpr (N == 10) {
      out.intrinsics = with_intrinsics_step(out.intrinsics, alpha.template tail<4>());
      if (!(out.intrinsics.fx > 0 && out.intrinsics.fy > 0)) {
        out.failure = "intrinsics estimation diverged (focal length <= 0)";
        return out;
      }
      current_camera = geometry::CameraModel(out.intrinsics);
    }
    ++out.iterations;
    // Converged: a step this small changes neither the weights nor the statistics measurably,
    // so those of this linearisation are kept (no extra pass over the nodes).
    if (alpha.template head<6>().norm() < config_.convergence_step) {
      out.converged = true;
      return finish();
    }
  }
}

template PoseSolution PoseSolver::solve_terms<6>(std::span<MeasurementTerm<6>* const>,
                                                 const Eigen::Isometry3d&,
                                                 const geometry::CameraModel&) const;
template PoseSolution PoseSolver::solve_terms<10>(std::span<MeasurementTerm<10>* const>,
                                                  const Eigen::Isometry3d&,
                                                  const geometry::CameraModel&) const;

}  // namespace vigor::edge_tracker
