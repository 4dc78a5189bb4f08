#pragma once
// What the simulated eye-in-hand camera sees, as parameters: the TRUE cell geometry (the camera
// mount, the turntable and where the part sits on it), the CAD model, the camera, and how real
// the image looks. The geometry keys and defaults are robot_sim's (sim_parameters.cpp), so that a
// launch file gives both processes the same values; the part's pose on the turntable is ours
// (robot_sim does not need it).

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/robot_sim/cell.hpp"
#include "vigor/scene/renderer.hpp"

namespace vigor::runtime {
class Parameters;
}

namespace vigor::sim {

struct CellViewConfig {
  std::vector<double> camera_from_flange_translation;  // m
  std::vector<double> camera_from_flange_rotation;     // rotation vector, rad
  bool turntable_enabled = false;
  double turntable_angle = 0;  // rad: used while the joint state carries no turntable entry
  std::vector<double> base_from_turntable_translation;
  std::vector<double> base_from_turntable_rotation;
  std::vector<double> turntable_from_part_translation;
  std::vector<double> turntable_from_part_rotation;

  std::string model_file;
  std::string camera_info_file;  // empty: the nominal camera (640 x 480, f = 800 px, no distortion)

  int supersampling = 3;
  double noise_sigma = 2;
  double blur_sigma = 0;
  bool clutter = true;
  double background_grey = 60;
  int clutter_seed = 1;
  double occlusion_fraction = 0;
  bool occlusion_ellipse = false;
  double manufacturing_error = 0;  // m
  int seed = 1;

  // Binds every field to `p` (defaults applied at once). Keys: camera_from_flange.*,
  // turntable.enabled, turntable.angle, turntable.base_from_turntable.*,
  // turntable.turntable_from_part.*, model_file, camera_info_file, render.*.
  void declare(runtime::Parameters& p);

  robot_sim::CellGeometry cell_geometry() const;
  Eigen::Isometry3d turntable_from_part() const;
  scene::RenderOptions render_options() const;
  // From camera_info_file (throws std::runtime_error naming the file and the field), else nominal.
  geometry::CameraIntrinsics intrinsics() const;
};

}  // namespace vigor::sim
