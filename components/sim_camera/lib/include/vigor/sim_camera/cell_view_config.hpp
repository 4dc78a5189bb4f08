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
#include "vigor/sim_camera/render_config.hpp"

namespace vigor::runtime {
class Parameters;
}

namespace vigor::sim_camera {

struct CellViewConfig : RenderConfig {
  cell::CellModelParameters cell;  // the truth it renders

  std::string model_file;
  std::string camera_info_file;  // empty: the nominal camera (640 x 480, f = 800 px, no distortion)

  // Binds every field to `p` (defaults applied at once). Keys: cell.*, model_file,
  // camera_info_file, render.*.
  void declare(runtime::Parameters& p);

  // From camera_info_file (throws std::runtime_error naming the file and the field), else nominal.
  geometry::CameraIntrinsics intrinsics() const;
};

}  // namespace vigor::sim_camera
