#pragma once
// What the fixed-stereo servo believes about its cameras: each camera's intrinsics and its pose
// in the robot base frame, with the residuals and uncertainties of the calibration that produced
// them (`vigor calibrate-rig`). Never the simulator's truth; never changed behind the servo's
// back (a moved rig is a new calibration, or the projective goal transfer of paper §3.3).
//
// File (YAML, one map per camera, every key required):
//   cameras:
//     left:
//       image_size: [1024, 768]
//       intrinsics: [fx, fy, cx, cy]                  # px
//       distortion: [k1, k2, p1, p2, k3]              # plumb_bob
//       base_from_camera: {translation: [..], rotation: [..]}   # m, rotation vector rad
//       residual_rms_px: 0.02                         # over `points` correspondences
//       points: 240
//       std: {camera_from_base_translation: [..], camera_from_base_rotation: [..],
//             focal: [..], principal_point: [..]}     # one standard deviation each
//     right: ...
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vigor/geometry/camera_model.hpp"

namespace vigor::stereo {

struct CameraCalibration {
  std::string name;  // "left", "right"
  geometry::CameraIntrinsics intrinsics;
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  double residual_rms_px = 0;
  int points = 0;
  int rejected = 0;  // sightings the solve left out as inconsistent (not kept in the file)
  // One standard deviation of the solve (OpenCV's, from the residual and the Jacobian), in the
  // parameters it estimated: camera_from_base's translation (m) and rotation vector (rad).
  Eigen::Vector3d std_translation = Eigen::Vector3d::Zero();
  Eigen::Vector3d std_rotation = Eigen::Vector3d::Zero();
  Eigen::Vector2d std_focal = Eigen::Vector2d::Zero();
  Eigen::Vector2d std_principal_point = Eigen::Vector2d::Zero();

  Eigen::Isometry3d camera_from_base() const { return base_from_camera.inverse(); }
};

struct RigCalibration {
  std::vector<CameraCalibration> cameras;
  // nullptr when there is no camera of that name.
  const CameraCalibration* find(const std::string& name) const;
};

// Throws std::runtime_error "<file>:<line>: <key>: ..." on the first problem (missing key,
// wrong size, NaN, a focal length not positive, a camera named twice).
RigCalibration load_rig_calibration(const std::string& path);
// Written atomically (a temporary file renamed). Throws if it cannot write.
void save_rig_calibration(const std::string& path, const RigCalibration& rig,
                          const std::string& comment);

// "left,right" -> {"left", "right"} (empty entries dropped): the cameras a process is given.
std::vector<std::string> camera_names(const std::string& comma_separated);

// The names under `key` of a YAML file whose `key` is a map of cameras (the rig calibration, the
// image goal). Throws std::runtime_error "<file>:<line>: ..." when it cannot be read or `key` is
// not a non-empty map.
std::vector<std::string> camera_names_in_file(const std::string& path, const std::string& key);

}  // namespace vigor::stereo
