#include "vigor/sim_camera/eye_in_hand_view.hpp"

#include <cmath>
#include <stdexcept>

#include "vigor/kinematics/rx90.hpp"

namespace vigor::sim_camera {

EyeInHandView::EyeInHandView(kinematics::ArmModel arm, cell::CellModel cell, scene::Model model,
                             geometry::CameraModel camera, const scene::RenderOptions& options)
    : arm_(std::move(arm)),
      cell_(cell),
      model_(std::move(model)),
      renderer_(model_, camera, options) {}

EyeInHandView EyeInHandView::from_config(const CellViewConfig& config) {
  scene::Model model;
  try {
    model = scene::load_model(config.model_file);
  } catch (const std::exception& e) {
    throw std::runtime_error("model_file: " + std::string(e.what()));
  }
  geometry::CameraIntrinsics intrinsics;
  try {
    intrinsics = config.intrinsics();
  } catch (const std::exception& e) {
    throw std::runtime_error("camera_info_file: " + std::string(e.what()));
  }
  return EyeInHandView(kinematics::rx90_model(), config.cell.model(), std::move(model),
                       geometry::CameraModel(intrinsics), config.render_options());
}

Eigen::Isometry3d EyeInHandView::camera_from_object(const kinematics::JointVector& q,
                                                    double turntable_angle) const {
  return cell_.camera_from_part(arm_, q, turntable_angle);
}

cv::Mat EyeInHandView::render(const kinematics::JointVector& q, double turntable_angle) {
  return renderer_.render(camera_from_object(q, turntable_angle)).image;
}

std::optional<CellJoints> cell_joints_from(const std::vector<std::string>& names,
                                           const std::vector<double>& positions, std::string* why) {
  const auto fail = [&](const std::string& what) -> std::optional<CellJoints> {
    if (why) *why = what;
    return std::nullopt;
  };
  if (positions.size() < static_cast<size_t>(kinematics::kJointCount)) {
    return fail("position has " + std::to_string(positions.size()) +
                " entries, expected at least " + std::to_string(kinematics::kJointCount));
  }
  CellJoints joints;
  for (int i = 0; i < kinematics::kJointCount; ++i) {
    const double v = positions[static_cast<size_t>(i)];
    if (!std::isfinite(v)) return fail("position[" + std::to_string(i) + "] is not finite");
    joints.q(i) = v;
  }
  size_t turntable = positions.size();
  for (size_t i = kinematics::kJointCount; i < names.size() && i < positions.size(); ++i) {
    if (names[i] == "turntable") turntable = i;
  }
  if (turntable == positions.size() &&
      positions.size() > static_cast<size_t>(kinematics::kJointCount)) {
    turntable = static_cast<size_t>(kinematics::kJointCount);
  }
  if (turntable < positions.size()) {
    if (!std::isfinite(positions[turntable])) {
      return fail("position[" + std::to_string(turntable) + "] (turntable) is not finite");
    }
    joints.turntable_angle = positions[turntable];
  }
  return joints;
}

}  // namespace vigor::sim_camera
