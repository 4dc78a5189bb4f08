#pragma once
// How real a simulated camera's image looks (keys render.*), for every simulated camera of the
// cell: the eye-in-hand one (cell_view_config.hpp) and the fixed stereo rig (rig_view.hpp).
#include "vigor/scene/renderer.hpp"

namespace vigor::runtime {
class Parameters;
}

namespace vigor::sim_camera {

struct RenderConfig {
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

  // Keys render.*, defaults applied at once.
  void declare_render(runtime::Parameters& p);
  scene::RenderOptions render_options() const;
};

}  // namespace vigor::sim_camera
