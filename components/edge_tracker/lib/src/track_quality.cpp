#include "vigor/edge_tracker/track_quality.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <vigor/geometry/se3.hpp>

#include "image_sampling.hpp"

namespace vigor::edge_tracker {

namespace {

std::string format(double value, int precision = 3) {
  std::ostringstream s;
  s.precision(precision);
  s << value;
  return s.str();
}

}  // namespace

TrackQuality::TrackQuality(QualityConfig config) : config_(config) {
  if (config_.min_nodes < 1 || config_.min_inliers < 1 ||
      !(config_.min_inlier_fraction >= 0 && config_.min_inlier_fraction <= 1) ||
      !(config_.max_residual_px > 0) || !(config_.max_projection_angle_deg > 0)) {
    throw std::invalid_argument("TrackQuality: positive limits expected");
  }
}

double TrackQuality::mean_projection_angle_deg(const cv::Mat& gray,
                                               const std::vector<Measurement>& measurements,
                                               const Eigen::Isometry3d& camera_from_object,
                                               const geometry::CameraModel& camera,
                                               int& counted) const {
  double sum = 0;
  counted = 0;
  for (const Measurement& m : measurements) {
    Eigen::Vector2d pixel;
    if (!camera.project(camera_from_object * m.node.point_object, pixel)) continue;
    if (!camera.in_image(pixel, 1.0)) continue;
    const Eigen::Vector2d g = detail::gradient(gray, pixel);
    const double magnitude = g.norm();
    if (magnitude < config_.min_gradient) continue;
    const double cosine = std::min(1.0, std::abs(g.dot(m.node.normal)) / magnitude);
    sum += std::acos(cosine);
    ++counted;
  }
  return counted > 0 ? sum / counted * 180.0 / std::numbers::pi : 90.0;
}

QualityReport TrackQuality::assess(const cv::Mat& gray,
                                   const std::vector<Measurement>& measurements,
                                   const PoseSolution& solution,
                                   const Eigen::Isometry3d& frame_start_pose,
                                   const geometry::CameraModel& camera) const {
  QualityReport q;
  q.nodes = static_cast<int>(measurements.size());
  auto lost = [&q](std::string reason) {
    q.lost = true;
    q.reason = std::move(reason);
    q.score = 0;
    return q;
  };
  if (q.nodes < config_.min_nodes) {
    return lost("only " + std::to_string(q.nodes) + " nodes on visible edges (need " +
                std::to_string(config_.min_nodes) + ")");
  }
  if (!solution.valid) return lost(solution.failure);
  if (!geometry::is_finite(solution.camera_from_object) || !solution.covariance.allFinite()) {
    return lost("non-finite pose or covariance");
  }
  for (double w : solution.weights) {
    if (w >= config_.inlier_weight) ++q.inliers;
  }
  q.inlier_fraction = static_cast<double>(q.inliers) / q.nodes;
  if (q.inliers < config_.min_inliers || q.inlier_fraction < config_.min_inlier_fraction) {
    return lost("only " + std::to_string(q.inliers) + " of " + std::to_string(q.nodes) +
                " nodes matched an image edge (need " + std::to_string(config_.min_inliers) +
                " and " + format(100 * config_.min_inlier_fraction) + " %)");
  }
  if (solution.residual_rms_px > config_.max_residual_px) {
    return lost("residual " + format(solution.residual_rms_px) + " px exceeds " +
                format(config_.max_residual_px) + " px");
  }
  q.frame_translation_m =
      (solution.camera_from_object.translation() - frame_start_pose.translation()).norm();
  q.frame_rotation_rad = geometry::so3_log(solution.camera_from_object.linear() *
                                           frame_start_pose.linear().transpose())
                             .norm();
  if (q.frame_translation_m > config_.max_translation_per_frame_m ||
      q.frame_rotation_rad > config_.max_rotation_per_frame_rad) {
    return lost("implausible jump in one frame: " + format(1000 * q.frame_translation_m) +
                " mm, " + format(q.frame_rotation_rad * 180 / std::numbers::pi) + " deg");
  }
  int counted = 0;
  q.mean_projection_angle_deg =
      mean_projection_angle_deg(gray, measurements, solution.camera_from_object, camera, counted);
  if (counted < config_.min_inliers) {
    return lost("only " + std::to_string(counted) +
                " projected nodes lie on an image gradient at the estimated pose");
  }
  if (q.mean_projection_angle_deg > config_.max_projection_angle_deg) {
    return lost("projection-angle test: mean " + format(q.mean_projection_angle_deg) +
                " deg between image gradients and model normals exceeds " +
                format(config_.max_projection_angle_deg) + " deg");
  }
  q.lost = false;
  const double rms = solution.residual_rms_px;
  q.score = q.inlier_fraction * (1.0 - q.mean_projection_angle_deg / 90.0) / (1.0 + rms * rms);
  return q;
}

}  // namespace vigor::edge_tracker
