#pragma once
// Step (d)-(e) of Fig. 3: the normal equations of eqs. 9-11 summed over measurement terms
// (measurement_term.hpp: the edge nodes of a camera, edge_term.hpp; the intrinsics prior,
// intrinsics_prior_term.hpp), solved by iteratively reweighted least squares (each term
// re-weights its rows at every linearisation), and the update of eq. 12, iterated
// (Gauss-Newton) within one frame:
//   O = sum over terms (eq. 9),  C = sum over terms (eq. 10),  alpha = C^-1 O (eq. 11),
//   E_{k+1} = E_k exp(sum_i alpha_i G_i) (eq. 12),
// with four more parameters (fx, fy, cx, cy; §2.6) when intrinsics are estimated.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>
#include <vector>
#include <vigor/edge_tracker/edge_term.hpp>
#include <vigor/edge_tracker/intrinsics_prior_term.hpp>
#include <vigor/edge_tracker/measurement_term.hpp>
#include <vigor/edge_tracker/robust_weights.hpp>
#include <vigor/geometry/camera_model.hpp>
#include <vigor/geometry/se3.hpp>

namespace vigor::edge_tracker {

struct PoseSolverConfig {
  int max_iterations = 8;
  double min_sigma_px = 0.5;  // floor of the robust scale
  // Floor of the first iteration, halved at each next one down to min_sigma_px (edge_term.hpp:
  // a pan's image motion seen along a few edges only). 2.5 px: at Tukey's 4.685 a node 12 px
  // off (the search range) still counts in the first step.
  double initial_min_sigma_px = 2.5;
  double tukey_c = kTukeyC;  // in units of sigma
  // Stop when |alpha| (m, rad) falls below: 1 um / 1 urad, far below the jitter (~5 um).
  double convergence_step = 1e-6;
  double max_rotation_step_rad = 0.2;  // larger Gauss-Newton steps are shortened (same direction)
  // ... and steps moving the object by more than this fraction of its distance: a nearly
  // degenerate linearisation (clutter matched along a weak direction) once threw the pose behind
  // the camera in one step (tracker_speed_limit, no prediction, 0.2 rad/s).
  double max_translation_step_fraction = 0.2;
  // On-line intrinsics (§2.6) are weakly observable from one view (focal length trades against
  // depth, the principal point against rotation), so they are estimated with a Gaussian prior
  // around `intrinsics_prior_mean` (the nominal calibration; when unset, the camera passed to
  // solve()): each of fx, fy, cx, cy has std intrinsics_prior_px, in units where the image
  // residuals have the robust scale sigma.
  // A prior passed to solve() (the tracker's running estimate, intrinsics_filter.hpp) replaces
  // this one.
  bool estimate_intrinsics = false;
  double intrinsics_prior_px = 5.0;
  std::optional<geometry::CameraIntrinsics> intrinsics_prior_mean;
};

// The statistics (covariance, weights, residuals, sigma) are those of the last linearisation: at
// the returned pose after max_iterations, or just before the final step when it converged (a
// step below convergence_step changes them by nothing measurable).
struct PoseSolution {
  bool valid = false;
  std::string failure;  // why, when !valid
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
  geometry::CameraIntrinsics intrinsics;
  // Of the object-frame twist delta with E_true = E exp(delta) (m, rad; translation first):
  // sigma^2 C^-1 (the pose block of it when intrinsics are estimated too).
  geometry::Matrix6d covariance = geometry::Matrix6d::Zero();
  std::vector<int> chosen;        // per measurement: hypothesis used, -1 if none
  std::vector<double> residuals;  // per measurement, pixels (0 if none)
  std::vector<double> weights;    // per measurement, Tukey weight (0 if none)
  double sigma_px = 0;            // robust scale of the last iteration
  double residual_rms_px = 0;     // weighted RMS of the residuals
  double weight_sum = 0;
  int iterations = 0;      // updates applied
  bool converged = false;  // the last update was below convergence_step
  // With intrinsics estimation: what this frame's measurements alone say about (fx, fy, cx, cy)
  // with the pose marginalised out (the Schur complement of the pose block, divided by
  // sigma^2; 1/px^2). Zero otherwise.
  Eigen::Matrix4d intrinsics_information = Eigen::Matrix4d::Zero();
};

class PoseSolver {
 public:
  explicit PoseSolver(PoseSolverConfig config = {});

  // The edge nodes of one camera (and the intrinsics prior when they are estimated). `camera` is
  // the starting point of the intrinsics too when they are estimated; `prior`, if given,
  // replaces the configured one.
  PoseSolution solve(const std::vector<Measurement>& measurements,
                     const Eigen::Isometry3d& camera_from_object,
                     const geometry::CameraModel& camera,
                     const IntrinsicsPrior* prior = nullptr) const;

  // Any terms (N = 6: the pose; N = 10: the pose and the intrinsics of `camera`). The first one
  // is the reference camera's image term, whose robust scale sets the units. Fills everything
  // but the per-measurement statistics (chosen, residuals, weights) and sigma_px, which are the
  // terms' own.
  template <int N>
  PoseSolution solve_terms(std::span<MeasurementTerm<N>* const> terms,
                           const Eigen::Isometry3d& camera_from_object,
                           const geometry::CameraModel& camera) const;

  const PoseSolverConfig& config() const { return config_; }

 private:
  template <int N>
  PoseSolution solve_edges(const std::vector<Measurement>& measurements,
                           const Eigen::Isometry3d& camera_from_object,
                           const geometry::CameraModel& camera, const IntrinsicsPrior& prior) const;

  PoseSolverConfig config_;
};

extern template PoseSolution PoseSolver::solve_terms<6>(std::span<MeasurementTerm<6>* const>,
                                                        const Eigen::Isometry3d&,
                                                        const geometry::CameraModel&) const;
extern template PoseSolution PoseSolver::solve_terms<10>(std::span<MeasurementTerm<10>* const>,
                                                         const Eigen::Isometry3d&,
                                                         const geometry::CameraModel&) const;

}  // namespace vigor::edge_tracker
