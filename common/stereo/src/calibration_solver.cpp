#include "vigor/stereo/calibration_solver.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <set>
#include <stdexcept>

#include "vigor/geometry/se3.hpp"

namespace vigor::stereo {

namespace {

// Hartley & Zisserman's normalised DLT for the camera matrix: points moved to their centroid
// and scaled to mean distance sqrt(3) (3-D) and sqrt(2) (2-D), then the SVD of the 2n x 12
// system, then back.
Eigen::Matrix<double, 3, 4> projection_by_dlt(const std::vector<PatchCorrespondence>& c) {
  const auto n = static_cast<Eigen::Index>(c.size());
  Eigen::Vector3d mean3 = Eigen::Vector3d::Zero();
  Eigen::Vector2d mean2 = Eigen::Vector2d::Zero();
  for (const auto& x : c) {
    mean3 += x.point_in_base;
    mean2 += x.pixel;
  }
  mean3 /= static_cast<double>(n);
  mean2 /= static_cast<double>(n);
  double d3 = 0, d2 = 0;
  for (const auto& x : c) {
    d3 += (x.point_in_base - mean3).norm();
    d2 += (x.pixel - mean2).norm();
  }
  const double s3 = std::sqrt(3.0) * static_cast<double>(n) / d3;
  const double s2 = std::sqrt(2.0) * static_cast<double>(n) / d2;
  Eigen::Matrix4d U = Eigen::Matrix4d::Identity();
  U.topLeftCorner<3, 3>() *= s3;
  U.topRightCorner<3, 1>() = -s3 * mean3;
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  T.topLeftCorner<2, 2>() *= s2;
  T.topRightCorner<2, 1>() = -s2 * mean2;
  Eigen::MatrixXd A(2 * n, 12);
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto& x = c[static_cast<std::size_t>(i)];
    const Eigen::Vector4d X = U * x.point_in_base.homogeneous();
    const Eigen::Vector3d u = T * x.pixel.homogeneous();
    A.row(2 * i) << Eigen::RowVector4d::Zero(), -u.z() * X.transpose(), u.y() * X.transpose();
    A.row(2 * i + 1) << u.z() * X.transpose(), Eigen::RowVector4d::Zero(), -u.x() * X.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd p = svd.matrixV().col(11);
  Eigen::Matrix<double, 3, 4> Pn;
  Pn << p.segment<4>(0).transpose(), p.segment<4>(4).transpose(), p.segment<4>(8).transpose();
  return T.inverse() * Pn * U;
}

}  // namespace

CameraCalibration calibrate_fixed_camera(const std::string& name, int width, int height,
                                         const std::vector<PatchCorrespondence>& correspondences,
                                         DistortionFit distortion) {
  if (correspondences.size() < 12) {
    throw std::invalid_argument("calibration of " + name + ": " +
                                std::to_string(correspondences.size()) +
                                " patch sightings, at least 12 needed");
  }
  // The points must fill a volume: the smallest principal spread against the largest.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& c : correspondences) mean += c.point_in_base;
  mean /= static_cast<double>(correspondences.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& c : correspondences) {
    const Eigen::Vector3d d = c.point_in_base - mean;
    scatter += d * d.transpose();
  }
  const Eigen::Vector3d spread = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter)
                                     .eigenvalues()
                                     .cwiseMax(0.0)
                                     .cwiseSqrt();
  if (spread(0) < 0.01 * spread(2)) {
    throw std::invalid_argument("calibration of " + name +
                                ": the patch positions lie in a plane; show them at poses that "
                                "fill a volume (different heights and depths)");
  }

  // Seed: K from the DLT's projection matrix.
  const Eigen::Matrix<double, 3, 4> P = projection_by_dlt(correspondences);
  cv::Mat Pcv(3, 4, CV_64F), K0, R0, C0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) Pcv.at<double>(r, c) = P(r, c);
  }
  cv::decomposeProjectionMatrix(Pcv, K0, R0, C0);
  K0 /= K0.at<double>(2, 2);
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  K.at<double>(0, 0) = std::abs(K0.at<double>(0, 0));
  K.at<double>(1, 1) = std::abs(K0.at<double>(1, 1));
  // A principal point outside the image (the DLT thrown by a mis-identified sighting) is no
  // seed: the image centre is.
  const double cx = K0.at<double>(0, 2), cy = K0.at<double>(1, 2);
  const bool inside = cx > 0 && cx < width - 1 && cy > 0 && cy < height - 1;
  K.at<double>(0, 2) = inside ? cx : 0.5 * (width - 1);
  K.at<double>(1, 2) = inside ? cy : 0.5 * (height - 1);
  if (!cv::checkRange(K) || K.at<double>(0, 0) <= 0) {
    throw std::runtime_error("calibration of " + name + ": the linear solution is degenerate");
  }

  // A sighting whose patches were mis-identified fits nothing: solve, drop the sightings far
  // beyond the others' residual, solve again (at most three rounds).
  std::vector<PatchCorrespondence> kept = correspondences;
  cv::Mat dist, std_intrinsics, std_extrinsics, per_view;
  std::vector<cv::Mat> rvecs, tvecs;
  double rms = 0;
  int rejected = 0;
  const cv::Mat K_seed = K.clone();
  int flags = cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K3;
  if (distortion != DistortionFit::kK1K2) flags |= cv::CALIB_FIX_K2;
  if (distortion == DistortionFit::kNone) flags |= cv::CALIB_FIX_K1;
  for (int round = 0; round < 4; ++round) {
    std::vector<std::vector<cv::Point3f>> object(1);
    std::vector<std::vector<cv::Point2f>> image(1);
    for (const auto& c : kept) {
      object[0].emplace_back(static_cast<float>(c.point_in_base.x()),
                             static_cast<float>(c.point_in_base.y()),
                             static_cast<float>(c.point_in_base.z()));
      image[0].emplace_back(static_cast<float>(c.pixel.x()), static_cast<float>(c.pixel.y()));
    }
    K = K_seed.clone();
    dist = cv::Mat::zeros(5, 1, CV_64F);
    try {
      rms = cv::calibrateCamera(
          object, image, cv::Size(width, height), K, dist, rvecs, tvecs, std_intrinsics,
          std_extrinsics, per_view, flags,
          cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-12));
    } catch (const cv::Exception& e) {
      throw std::runtime_error("calibration of " + name + ": " + e.err);
    }
    if (!std::isfinite(rms)) throw std::runtime_error("calibration of " + name + ": no solution");
    if (round == 3) break;
    std::vector<cv::Point2f> projected;
    cv::projectPoints(object[0], rvecs[0], tvecs[0], K, dist, projected);
    std::vector<double> errors;
    for (std::size_t i = 0; i < projected.size(); ++i) {
      errors.push_back(std::hypot(projected[i].x - image[0][i].x, projected[i].y - image[0][i].y));
    }
    std::vector<double> sorted = errors;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                     sorted.end());
    const double limit = std::max(0.5, 8.0 * sorted[sorted.size() / 2]);
    // A sighting goes as a whole when one of its patches is off: its ordering was wrong.
    std::set<int> bad_sightings;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      if (errors[i] > limit && kept[i].sighting >= 0) bad_sightings.insert(kept[i].sighting);
    }
    std::vector<PatchCorrespondence> inliers;
    for (std::size_t i = 0; i < kept.size(); ++i) {
      if (errors[i] <= limit && !bad_sightings.count(kept[i].sighting)) inliers.push_back(kept[i]);
    }
    if (inliers.size() == kept.size()) break;
    rejected += static_cast<int>(kept.size() - inliers.size());
    if (inliers.size() < 12) {
      throw std::runtime_error("calibration of " + name + ": only " +
                               std::to_string(inliers.size()) +
                               " sightings agree with each other; the patches were not identified "
                               "reliably");
    }
    kept = std::move(inliers);
  }

  CameraCalibration out;
  out.name = name;
  out.intrinsics.width = width;
  out.intrinsics.height = height;
  out.intrinsics.fx = K.at<double>(0, 0);
  out.intrinsics.fy = K.at<double>(1, 1);
  out.intrinsics.cx = K.at<double>(0, 2);
  out.intrinsics.cy = K.at<double>(1, 2);
  out.intrinsics.distortion_model = geometry::DistortionModel::kPlumbBob;
  out.intrinsics.distortion.assign(dist.ptr<double>(), dist.ptr<double>() + 5);
  const Eigen::Vector3d r(rvecs[0].at<double>(0), rvecs[0].at<double>(1), rvecs[0].at<double>(2));
  const Eigen::Vector3d t(tvecs[0].at<double>(0), tvecs[0].at<double>(1), tvecs[0].at<double>(2));
  out.base_from_camera = geometry::from_translation_rotvec(t, r).inverse();
  out.residual_rms_px = rms;
  out.points = static_cast<int>(kept.size());
  out.rejected = rejected;
  auto sd = [](const cv::Mat& m, int i) { return m.empty() ? 0.0 : m.at<double>(i); };
  out.std_focal = {sd(std_intrinsics, 0), sd(std_intrinsics, 1)};
  out.std_principal_point = {sd(std_intrinsics, 2), sd(std_intrinsics, 3)};
  out.std_rotation = {sd(std_extrinsics, 0), sd(std_extrinsics, 1), sd(std_extrinsics, 2)};
  out.std_translation = {sd(std_extrinsics, 3), sd(std_extrinsics, 4), sd(std_extrinsics, 5)};
  return out;
}

}  // namespace vigor::stereo
