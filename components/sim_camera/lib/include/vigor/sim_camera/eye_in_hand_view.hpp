#pragma once
// The image of the eye-in-hand camera of the simulated cell: forward kinematics to the flange,
// the cell model (camera mount, the part on its turntable: cell::CellModel::camera_from_part),
// and the scene renderer (paper §2, Fig. 4).
//
// Not thread-safe (the KDL solvers and the renderer keep scratch state): one per thread.

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vigor/cell/cell_model.hpp"
#include "vigor/geometry/camera_model.hpp"
#include "vigor/kinematics/arm_model.hpp"
#include "vigor/scene/model.hpp"
#include "vigor/scene/renderer.hpp"
#include "vigor/sim_camera/cell_view_config.hpp"

namespace vigor::sim_camera {

class EyeInHandView {
 public:
  EyeInHandView(kinematics::ArmModel arm, cell::CellModel cell, scene::Model model,
                geometry::CameraModel camera, const scene::RenderOptions& options);
  // The RX90 (nominal), the model and camera files and the options of `config`. Throws
  // std::runtime_error naming the file if the model or the camera_info cannot be read.
  static EyeInHandView from_config(const CellViewConfig& config);

  Eigen::Isometry3d camera_from_object(const kinematics::JointVector& q,
                                       double turntable_angle) const;
  // CV_8UC1 of the camera's size. The noise sequence advances with every call.
  cv::Mat render(const kinematics::JointVector& q, double turntable_angle);

  const geometry::CameraModel& camera() const { return renderer_.camera(); }
  const scene::Model& model() const { return model_; }
  const cell::CellModel& cell() const { return cell_; }

 private:
  kinematics::ArmModel arm_;
  cell::CellModel cell_;
  scene::Model model_;
  scene::SceneRenderer renderer_;
};

// The arm's joints and the turntable angle read from a joint state (names and positions as in
// robot/joint_state): the first six positions are the arm, the entry named "turntable" (else a
// seventh position) the turntable. nullopt, with `why`, if fewer than six positions are given or
// one of them is not finite.
struct CellJoints {
  kinematics::JointVector q = kinematics::JointVector::Zero();
  std::optional<double> turntable_angle;
};
std::optional<CellJoints> cell_joints_from(const std::vector<std::string>& names,
                                           const std::vector<double>& positions,
                                           std::string* why = nullptr);

}  // namespace vigor::sim_camera
