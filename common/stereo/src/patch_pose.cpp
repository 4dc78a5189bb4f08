#include "vigor/stereo/patch_pose.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <opencv2/calib3d.hpp>

#include "vigor/geometry/se3.hpp"

namespace vigor::stereo {

namespace {

double reprojection_rms(const PatchLayout& layout, const geometry::CameraModel& camera,
                        const std::vector<std::size_t>& indices,
                        const std::vector<Eigen::Vector2d>& pixels,
                        const Eigen::Isometry3d& camera_from_flange) {
  double sum2 = 0;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    Eigen::Vector2d projected;
    if (!camera.project(camera_from_flange * layout.positions[indices[k]], projected)) {
      return std::numeric_limits<double>::infinity();
    }
    sum2 += (projected - pixels[k]).squaredNorm();
  }
  return std::sqrt(sum2 / static_cast<double>(indices.size()));
}

}  // namespace

std::optional<PatchPose> fit_patch_pose(const PatchLayout& layout,
                                        const geometry::CameraModel& camera,
                                        const std::vector<std::size_t>& indices,
                                        const std::vector<Eigen::Vector2d>& pixels,
                                        const std::optional<Eigen::Isometry3d>& guess,
                                        bool refine) {
  if (indices.size() != pixels.size() || indices.size() < 3) return std::nullopt;
  if (!guess && indices.size() < 4) return std::nullopt;
  // Undistorted normalised coordinates: the camera model's distortion is not OpenCV's to invert.
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    const Eigen::Vector3d& p = layout.positions[indices[k]];
    object.emplace_back(p.x(), p.y(), p.z());
    const Eigen::Vector3d ray = camera.unproject(pixels[k]);
    image.emplace_back(ray.x(), ray.y());
  }
  const cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat rvec(3, 1, CV_64F), tvec(3, 1, CV_64F);
  bool ok = false;
  try {
    if (guess) {
      const Eigen::Vector3d r = geometry::so3_log(guess->rotation());
      for (int i = 0; i < 3; ++i) {
        rvec.at<double>(i) = r(i);
        tvec.at<double>(i) = guess->translation()(i);
      }
      ok = cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
    } else {
      ok = cv::solvePnP(object, image, K, cv::noArray(), rvec, tvec, false, cv::SOLVEPNP_SQPNP);
      if (ok && refine) cv::solvePnPRefineLM(object, image, K, cv::noArray(), rvec, tvec);
    }
  } catch (const cv::Exception&) {
    return std::nullopt;
  }
  if (!ok || !cv::checkRange(rvec) || !cv::checkRange(tvec)) return std::nullopt;
  PatchPose out;
  out.camera_from_flange = geometry::from_translation_rotvec(
      {tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2)},
      {rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2)});
  out.rms_px = reprojection_rms(layout, camera, indices, pixels, out.camera_from_flange);
  if (!std::isfinite(out.rms_px)) return std::nullopt;
  // Seen from the side they face: a fit that shows the patches' backs is a mirror solution.
  const Eigen::Vector3d normal = out.camera_from_flange.linear() * layout.normal;
  const Eigen::Vector3d centre = out.camera_from_flange * layout.positions[indices[0]];
  if (normal.dot(centre) > 0) return std::nullopt;
  return out;
}

std::optional<RigidFit> fit_layout_to_points(const PatchLayout& layout,
                                             const std::vector<std::size_t>& indices,
                                             const std::vector<Eigen::Vector3d>& points) {
  if (indices.size() != points.size() || indices.size() < 3) return std::nullopt;
  Eigen::Matrix3Xd src(3, static_cast<Eigen::Index>(indices.size()));
  Eigen::Matrix3Xd dst(3, static_cast<Eigen::Index>(indices.size()));
  for (std::size_t k = 0; k < indices.size(); ++k) {
    src.col(static_cast<Eigen::Index>(k)) = layout.positions[indices[k]];
    dst.col(static_cast<Eigen::Index>(k)) = points[k];
  }
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, false);
  if (!T.allFinite()) return std::nullopt;
  RigidFit out;
  out.base_from_flange.matrix() = T;
  double sum2 = 0;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    sum2 += (out.base_from_flange * layout.positions[indices[k]] - points[k]).squaredNorm();
  }
  out.rms_m = std::sqrt(sum2 / static_cast<double>(indices.size()));
  return out;
}

}  // namespace vigor::stereo
