#pragma once
// The fixed stereo rig of paper §3 as it truly is (the simulators' truth, never the servo's
// belief): two cameras on a bar, `distance` from the point they look at, their optical axes
// converging (vergence) at the rig's fixation point. Keys `rig.*`, declared once here; the paper
// moves the rig between experiments (§4), so does an override of `rig.azimuth_deg` or
// `rig.look_at`.
//
//   rig centre   C = look_at + distance (cos el cos az, cos el sin az, sin el)   (base frame)
//   rig axes     z = (look_at - C) / |..|, x = z x up, y = z x x  (up: base z; y points down)
//   cameras      C -+ baseline/2 x, both aimed at C + z (baseline/2) / tan(vergence/2)
//
// Camera frames are optical (z forward, x right, y down), as everywhere in the project.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vigor/geometry/camera_model.hpp"

namespace vigor::runtime {
class Parameters;
}

namespace vigor::cell {

struct RigCamera {
  std::string name;  // "left", "right"
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  geometry::CameraIntrinsics intrinsics;
};

struct StereoRigParameters {
  std::vector<double> look_at;  // base frame, m
  double distance = 2.0, azimuth_deg = 0, elevation_deg = 25, baseline = 0.4, vergence_deg = 0;
  std::vector<double> image_size, principal_point, distortion;
  double focal_px = 1800;
  std::vector<double> reflections;  // base frame, x y z per glint, m
  double reflection_radius = 0.005;

  // Binds every field to `p` (defaults applied at once).
  void declare(runtime::Parameters& p);
  std::vector<RigCamera> cameras() const;
  std::vector<Eigen::Vector3d> reflection_points() const;
};

// The camera at `eye` looking at `target` with base z up in the image (a camera frame with
// x = forward x up, y = forward x x). Throws std::invalid_argument if forward is vertical.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

}  // namespace vigor::cell
