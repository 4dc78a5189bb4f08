#pragma once
// What the simulated eye-in-hand camera sees, as parameters: the cell model (the TRUE camera
// mount, turntable and part placement, common/cell: the same keys robot_sim reads, from the same
// world file), the CAD model, the camera, and how real the image looks.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vigor/cell/cell_model_parameters.hpp"
#include "vigor/geometry/camera_model.hpp"
#include "vigor/scene/renderer.hpp"

namespace vigor::runtime {
class Parameters;
}

namespace vigor::sim_camera {

struct CellViewConfig {
  cell::CellModelParameters cell;  // the truth it renders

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

  // Binds every field to `p` (defaults applied at once). Keys: cell.*, model_file,
  // camera_info_file, render.*.
  void declare(runtime::Parameters& p);

  scene::RenderOptions render_options() const;
  // From camera_info_file (throws std::runtime_error naming the file and the field), else nominal.
  geometry::CameraIntrinsics intrinsics() const;
};

}  // namespace vigor::sim_camera
