#include "vigor/edge_tracker/pose_verification.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "image_sampling.hpp"

namespace vigor::edge_tracker {

namespace {

std::string percent(double fraction) {
  std::ostringstream s;
  s.precision(3);
  s << 100 * fraction << " %";
  return s.str();
}

bool in_unit_interval(double x) { return x >= 0 && x <= 1; }

}  // namespace

PoseVerifier::PoseVerifier(VerificationConfig config) : config_(config) {
  if (!in_unit_interval(config_.min_contour_explained) ||
      !in_unit_interval(config_.min_gradient_agreement) ||
      !in_unit_interval(config_.inlier_weight) ||
      !(config_.agreement_angle_deg > 0 && config_.agreement_angle_deg < 90) ||
      !(config_.min_gradient >= 0) || !(config_.max_jump_px > 0)) {
    throw std::invalid_argument(
        "PoseVerifier: fractions in [0, 1], 0 < agreement_angle_deg < 90, max_jump_px > 0");
  }
}

Verification PoseVerifier::verify(const cv::Mat& gray, const std::vector<Measurement>& measurements,
                                  const std::vector<double>& weights,
                                  const Eigen::Isometry3d& camera_from_object,
                                  const geometry::CameraModel& camera) const {
  Verification v;
  if (measurements.empty()) {
    v.reason = "no node on the visible model edges";
    return v;
  }
  int inliers = 0, aligned = 0;
  const double cos_limit = std::cos(config_.agreement_angle_deg * std::numbers::pi / 180);
  for (size_t i = 0; i < measurements.size(); ++i) {
    if (i < weights.size() && weights[i] >= config_.inlier_weight) ++inliers;
    Eigen::Vector2d pixel;
    const TrackingNode& node = measurements[i].node;
    if (!camera.project(camera_from_object * node.point_object, pixel) ||
        !camera.in_image(pixel, 1))
      continue;
    const Eigen::Vector2d g = detail::gradient(gray, pixel);
    const double magnitude = g.norm();
    if (magnitude >= config_.min_gradient && std::abs(g.dot(node.normal)) >= cos_limit * magnitude)
      ++aligned;
  }
  const double n = static_cast<double>(measurements.size());
  v.contour_explained = inliers / n;
  v.gradient_agreement = aligned / n;
  v.score = v.contour_explained * v.gradient_agreement;
  if (v.contour_explained < config_.min_contour_explained) {
    v.reason = "verification: the pose explains " + percent(v.contour_explained) +
               " of the visible contour (need " + percent(config_.min_contour_explained) + ")";
  } else if (v.gradient_agreement < config_.min_gradient_agreement) {
    v.reason = "verification: the image gradient agrees with the model at " +
               percent(v.gradient_agreement) + " of the nodes (need " +
               percent(config_.min_gradient_agreement) + ")";
  } else {
    v.passed = true;
  }
  return v;
}

void PoseVerifier::check_stability(Verification& v, const std::vector<Measurement>& measurements,
                                   const Eigen::Isometry3d& camera_from_object,
                                   const Eigen::Isometry3d& expected,
                                   const geometry::CameraModel& camera) const {
  double sum = 0;
  int counted = 0;
  for (const Measurement& m : measurements) {
    Eigen::Vector2d now, then;
    if (!camera.project(camera_from_object * m.node.point_object, now) ||
        !camera.project(expected * m.node.point_object, then))
      continue;
    sum += (now - then).squaredNorm();
    ++counted;
  }
  if (counted == 0) return;
  v.jump_px = std::sqrt(sum / counted);
  if (v.passed && *v.jump_px > config_.max_jump_px) {
    v.passed = false;
    std::ostringstream s;
    s.precision(3);
    s << "verification: the pose moved the model's image by " << *v.jump_px
      << " px more than the predicted motion since the last frame (at most " << config_.max_jump_px
      << " px)";
    v.reason = s.str();
  }
}

}  // namespace vigor::edge_tracker
