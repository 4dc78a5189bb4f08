#pragma once
// A Gaussian prior on the reference camera's (fx, fy, cx, cy) as a measurement term (§2.6): the
// MAP objective's (k - mean)^T Lambda (k - mean), linearised around the current k. In the
// solve's units (image pixels at the robust scale sigma, measurement_term.hpp) it adds
// sigma^2 Lambda to the intrinsics block of C and sigma^2 Lambda (mean - k) to O.

#include <Eigen/Core>

#include <vigor/geometry/camera_model.hpp>
#include <vigor/edge_tracker/measurement_term.hpp>

namespace vigor::edge_tracker {

// A Gaussian prior on (fx, fy, cx, cy): its mean and information (inverse covariance, 1/px^2).
struct IntrinsicsPrior {
  Eigen::Vector4d mean = Eigen::Vector4d::Zero();
  Eigen::Matrix4d information = Eigen::Matrix4d::Zero();
};
Eigen::Vector4d intrinsics_vector(const geometry::CameraIntrinsics& k);  // (fx, fy, cx, cy)

class IntrinsicsPriorTerm final : public MeasurementTerm<10> {
 public:
  explicit IntrinsicsPriorTerm(const IntrinsicsPrior& prior) : prior_(prior) {}

  bool linearise(const Eigen::Isometry3d& camera_from_object, const geometry::CameraModel& camera,
                 std::string& failure) override;
  void add_to(NormalEquations<10>& equations, double pixel_variance) const override;
  bool is_prior() const override { return true; }

 private:
  IntrinsicsPrior prior_;
  Eigen::Vector4d offset_ = Eigen::Vector4d::Zero();  // mean - k at the last linearisation
};

}  // namespace vigor::edge_tracker
