#pragma once
// The pieces of the coded-target detector (target_detector.hpp): an ellipse as the affine image
// of the unit circle, sampling along it, the disk's measurement and the ring's code.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "vigor/stereo/target_detector.hpp"

namespace vigor::stereo::detail {

// x(rho, t) = c + rho A (cos t, sin t): rho = 1 is the centre disk's edge. A A^T = 4 C for an
// ellipse region of covariance C; A is known only up to a rotation on the right.
struct TargetEllipse {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  Eigen::Matrix2d A = Eigen::Matrix2d::Identity();

  Eigen::Vector2d at(double rho, double t) const;
  // The ellipse of a region with this covariance (px^2); nullopt if not positive definite.
  static std::optional<TargetEllipse> from_covariance(const Eigen::Vector2d& c,
                                                      const Eigen::Matrix2d& covariance);
};

// Bilinear grey level at p; nullopt outside the image.
std::optional<double> sample(const cv::Mat& mono8, const Eigen::Vector2d& p);

struct DiskMeasurement {
  TargetEllipse ellipse;
  double dark = 0, white = 0;
};
// Step 2 of the detector from the candidate's moment ellipse; nullopt if too faint, the gap not
// dark, or the ring would leave the image.
std::optional<DiskMeasurement> measure_disk(const cv::Mat& mono8, const TargetEllipse& initial,
                                            const TargetDetectorOptions& options);

struct CodeReading {
  TargetCode code = 0;  // as read, in reading order (not yet canonical)
  double bit_margin = 0;
};
// Step 3; nullopt if a sector is ambiguous or the backing is not dark.
std::optional<CodeReading> read_code(const cv::Mat& mono8, const DiskMeasurement& disk,
                                     const TargetDetectorOptions& options);

}  // namespace vigor::stereo::detail
