#include "vigor/edge_tracker/initialiser.hpp"

#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include <vigor/geometry/se3.hpp>

namespace vigor::edge_tracker {

PnpResult pose_from_correspondences(const std::vector<Eigen::Vector2d>& pixels,
                                    const std::vector<Eigen::Vector3d>& points_object,
                                    const geometry::CameraModel& camera, double max_rms_px) {
  PnpResult out;
  if (pixels.size() != points_object.size()) {
    out.reason = std::to_string(pixels.size()) + " image points for " +
                 std::to_string(points_object.size()) + " model points";
    return out;
  }
  if (pixels.size() < 4) {
    out.reason = "need at least 4 correspondences, got " + std::to_string(pixels.size());
    return out;
  }
  std::vector<cv::Point2d> rays;
  std::vector<cv::Point3d> object;
  for (size_t i = 0; i < pixels.size(); ++i) {
    if (!pixels[i].allFinite() || !points_object[i].allFinite()) {
      out.reason = "correspondence " + std::to_string(i) + " is not finite";
      return out;
    }
    const Eigen::Vector3d ray = camera.unproject(pixels[i]);
    rays.emplace_back(ray.x(), ray.y());
    object.emplace_back(points_object[i].x(), points_object[i].y(), points_object[i].z());
  }
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(object, rays, identity, cv::noArray(), rvec, tvec, false,
                      cv::SOLVEPNP_SQPNP)) {
      out.reason = "solvePnP found no pose";
      return out;
    }
    cv::solvePnPRefineLM(object, rays, identity, cv::noArray(), rvec, tvec);
  } catch (const cv::Exception& e) {
    out.reason = std::string("solvePnP failed: ") + e.what();
    return out;
  }
  const Eigen::Vector3d r(rvec.at<double>(0), rvec.at<double>(1), rvec.at<double>(2));
  const Eigen::Vector3d t(tvec.at<double>(0), tvec.at<double>(1), tvec.at<double>(2));
  out.camera_from_object = geometry::from_translation_rotvec(t, r);
  if (!geometry::is_finite(out.camera_from_object)) {
    out.reason = "solvePnP returned a non-finite pose";
    return out;
  }
  double sum = 0;
  for (size_t i = 0; i < pixels.size(); ++i) {
    Eigen::Vector2d projected;
    if (!camera.project(out.camera_from_object * points_object[i], projected)) {
      out.reason = "model point " + std::to_string(i) + " lies behind the camera at the PnP pose";
      return out;
    }
    sum += (projected - pixels[i]).squaredNorm();
  }
  out.rms_px = std::sqrt(sum / static_cast<double>(pixels.size()));
  if (out.rms_px > max_rms_px) {
    out.reason = "correspondences inconsistent: reprojection RMS " + std::to_string(out.rms_px) +
                 " px exceeds " + std::to_string(max_rms_px) + " px";
    return out;
  }
  out.ok = true;
  return out;
}

}  // namespace vigor::edge_tracker
