#include "vigor/sim_camera/cell_view_config.hpp"

#include <stdexcept>

#include "vigor/runtime/parameters.hpp"

#ifndef VIGOR_DEFAULT_MODEL_FILE
#define VIGOR_DEFAULT_MODEL_FILE "deploy/models/ship_part.obj"
#endif

namespace vigor::sim_camera {

void CellViewConfig::declare(runtime::Parameters& p) {
  using runtime::Range;
  cell.declare(p);

  p.declare("model_file", model_file, VIGOR_DEFAULT_MODEL_FILE,
            "CAD model of the part (.obj, .cao or .stl)");
  p.declare("camera_info_file", camera_info_file, "",
            "camera file of the simulated camera (ROS camera_info YAML or OpenCV calibration file, "
            "docs/deployment.md); empty: 640 x 480, f = 800 px, centre "
            "(319.5, 239.5), no distortion");

  declare_render(p);
}

geometry::CameraIntrinsics CellViewConfig::intrinsics() const {
  if (camera_info_file.empty()) return geometry::CameraIntrinsics{};
  return geometry::load_camera_info_yaml(camera_info_file);
}

}  // namespace vigor::sim_camera
