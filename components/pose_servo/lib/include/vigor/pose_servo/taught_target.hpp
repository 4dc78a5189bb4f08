#pragma once
// Teaching by showing (paper §2.4): the target E_t is the pose the tracker reports when the
// supervisor has placed the robot at the target. It is only meaningful with the model, the
// camera intrinsics and the camera -> end-effector transform it was taught with, so those are
// stored beside it and checked when it is reloaded.
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "vigor/runtime/atomic_file.hpp"
#include <vector>

namespace vigor::pose_servo {

struct TargetDependencies {
  std::string model_hash;              // FNV-1a 64 of the CAD model file, hex
  std::vector<double> intrinsics;      // fx fy skew cx cy width height, then distortion
  std::vector<double> camera_from_flange;  // tx ty tz rx ry rz (m, rotation vector)
};

struct TaughtTarget {
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
  TargetDependencies dependencies;
  int64_t taught_at_ns = 0;
};

using runtime::file_hash;  // the model file's hash guards the target

// Writes atomically (a temporary file, fsync, rename): a crash never leaves half a target.
void save_target(const std::string& path, const TaughtTarget& target);
// nullopt if the file does not exist; throws std::runtime_error naming the file and key if it is
// malformed.
std::optional<TaughtTarget> load_target(const std::string& path);
// Empty if `saved` was taught with `current`; otherwise why the target must be refused.
std::string dependency_mismatch(const TargetDependencies& saved, const TargetDependencies& current);

}  // namespace vigor::pose_servo
