#pragma once
// One cue's contribution to the pose solve, as DLR's M3T has modalities: each term linearises its
// residuals at the current estimate and adds its weighted rows to the normal equations of
// eqs. 9-10; PoseSolver sums the terms, solves them (eq. 11), updates the estimate (eq. 12) and
// asks the terms again. A second camera or another cue is another term.
//
// Parameters (N of them): the object-frame twist alpha of eq. 12 (translation first), then, when
// N = 10, (fx, fy, cx, cy) of the camera passed to the solver (§2.6).
// Units: the normal equations are in image pixels, as eqs. 9-10 are printed (C = sum w a a^T,
// O = sum w d a), at the robust scale sigma of the first term, the reference camera's image term.
// A term whose residuals have another scale brings them to that one: a prior multiplies its
// information by sigma^2, another camera its rows' weights by (sigma / its own sigma)^2.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vigor/geometry/camera_model.hpp>

namespace vigor::edge_tracker {

template <int N>
struct NormalEquations {
  Eigen::Matrix<double, N, N> C = Eigen::Matrix<double, N, N>::Zero();  // eq. 10
  Eigen::Matrix<double, N, 1> O = Eigen::Matrix<double, N, 1>::Zero();  // eq. 9
  // Over the image rows, for the fit's degrees of freedom and residual variance.
  double weight_sum = 0;
  double weighted_square_sum = 0;  // sum w d^2 (px^2, at the reference scale)
};

template <int N>
class MeasurementTerm {
 public:
  virtual ~MeasurementTerm() = default;

  // Called once at the start of each solve, before the first linearise().
  virtual void begin_solve() {}

  // Residuals, rows and robust weights at the estimate. `camera` is the reference camera, with
  // the estimated intrinsics when N = 10. False, with the reason in `failure`, if the term cannot
  // take part (then the solve fails).
  virtual bool linearise(const Eigen::Isometry3d& camera_from_object,
                         const geometry::CameraModel& camera, std::string& failure) = 0;
  // The robust scale of its image residuals at the last linearise() (px); 0 if it has none.
  virtual double robust_scale_px() const { return 0.0; }
  // Adds its contribution at the last linearisation; `pixel_variance` is sigma^2 of the
  // reference term (the units above).
  virtual void add_to(NormalEquations<N>& equations, double pixel_variance) const = 0;
  // A prior adds information but no measurement: it is left out of weight_sum and of what the
  // frame's measurements say (PoseSolution::intrinsics_information).
  virtual bool is_prior() const { return false; }
};

}  // namespace vigor::edge_tracker
