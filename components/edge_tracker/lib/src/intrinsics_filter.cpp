#include "vigor/edge_tracker/intrinsics_filter.hpp"

#include <Eigen/Cholesky>
#include <stdexcept>

namespace vigor::edge_tracker {

IntrinsicsFilter::IntrinsicsFilter(const geometry::CameraIntrinsics& calibration,
                                   IntrinsicsFilterConfig config)
    : calibration_(calibration), config_(config) {
  if (!(config_.prior_px > 0) || !(config_.memory_frames >= 1)) {
    throw std::invalid_argument("IntrinsicsFilter: prior_px > 0 and memory_frames >= 1 expected");
  }
  base_information_ = Eigen::Matrix4d::Identity() / (config_.prior_px * config_.prior_px);
  prior_.mean = intrinsics_vector(calibration);
  prior_.information = base_information_;
}

void IntrinsicsFilter::update(const geometry::CameraIntrinsics& estimate,
                              const Eigen::Matrix4d& information) {
  const Eigen::Vector4d mean = intrinsics_vector(estimate);
  if (!mean.allFinite() || !information.allFinite()) return;
  const double keep = 1.0 - 1.0 / config_.memory_frames;
  // Symmetrised: the Schur complement is symmetric only up to rounding.
  const Eigen::Matrix4d symmetric = 0.5 * (information + information.transpose());
  prior_.information =
      base_information_ + keep * (prior_.information - base_information_) + symmetric;
  prior_.mean = mean;
}

geometry::CameraIntrinsics IntrinsicsFilter::intrinsics() const {
  geometry::CameraIntrinsics k = calibration_;
  k.fx = prior_.mean(0);
  k.fy = prior_.mean(1);
  k.cx = prior_.mean(2);
  k.cy = prior_.mean(3);
  return k;
}

Eigen::Vector4d IntrinsicsFilter::standard_deviations() const {
  return prior_.information.ldlt().solve(Eigen::Matrix4d::Identity()).diagonal().cwiseSqrt();
}

}  // namespace vigor::edge_tracker
