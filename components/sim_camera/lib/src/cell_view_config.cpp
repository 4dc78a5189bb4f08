#include "vigor/sim/cell_view_config.hpp"

#include <stdexcept>

#include "vigor/geometry/se3.hpp"
#include "vigor/runtime/parameters.hpp"

#ifndef VIGOR_DEFAULT_MODEL_FILE
#define VIGOR_DEFAULT_MODEL_FILE "deploy/models/ship_part.obj"
#endif

namespace vigor::sim {

namespace {
Eigen::Isometry3d pose_of(const std::vector<double>& t, const std::vector<double>& r) {
  return geometry::from_translation_rotvec({t[0], t[1], t[2]}, {r[0], r[1], r[2]});
}
}  // namespace

void CellViewConfig::declare(runtime::Parameters& p) {
  using runtime::Range;
  // Same keys, defaults and ranges as robot_sim (components/robot_sim/src/sim_parameters.cpp).
  p.declare("camera_from_flange.translation", camera_from_flange_translation, {0, 0.08, -0.05},
            "eye-in-hand mount: translation of camera_from_flange, m", 3, Range{-2, 2});
  p.declare("camera_from_flange.rotation", camera_from_flange_rotation, {0, 0, 0},
            "eye-in-hand mount: rotation vector of camera_from_flange, rad", 3, Range{-4, 4});
  p.declare("turntable.enabled", turntable_enabled, false, "a turntable carries the part");
  p.declare("turntable.angle", turntable_angle, 0.0,
            "turntable angle, rad, while robot/joint_state carries no 'turntable' entry",
            Range{-7, 7});
  p.declare("turntable.base_from_turntable.translation", base_from_turntable_translation,
            {0.55, 0, 0}, "turntable axis position in the robot base frame, m", 3, Range{-5, 5});
  p.declare("turntable.base_from_turntable.rotation", base_from_turntable_rotation, {0, 0, 0},
            "turntable frame orientation in the base frame (its z is the axis), rad", 3,
            Range{-4, 4});
  // Default: the part's centre on the optical axis of the camera at robot_sim's ready pose
  // (camera at (0.508, -0.08, 0.375) m in the base frame, looking down, its x axis along -x of
  // the base), the plate (10 mm thick) resting on the table, its long side along the image's.
  p.declare("turntable.turntable_from_part.translation", turntable_from_part_translation,
            {-0.041624, -0.08, 0.01},
            "the part on the turntable (or, without one, in the turntable frame): translation, m",
            3, Range{-5, 5});
  p.declare("turntable.turntable_from_part.rotation", turntable_from_part_rotation, {0, 0, 0},
            "the part on the turntable: rotation vector, rad", 3, Range{-4, 4});

  p.declare("model_file", model_file, VIGOR_DEFAULT_MODEL_FILE, "CAD model of the part (OBJ)");
  p.declare("camera_info_file", camera_info_file, "",
            "camera_info YAML of the simulated camera; empty: 640 x 480, f = 800 px, centre "
            "(319.5, 239.5), no distortion");

  p.declare("render.supersampling", supersampling, 3,
            "canvas pixels per image pixel each way (anti-aliasing)", Range{1, 8});
  p.declare("render.noise_sigma", noise_sigma, 2.0, "Gaussian sensor noise, grey levels",
            Range{0, 100});
  p.declare("render.blur_sigma", blur_sigma, 0.0, "Gaussian blur (defocus), pixels", Range{0, 20});
  p.declare("render.clutter", clutter, true,
            "textured table (background clutter) under the part; false: uniform grey");
  p.declare("render.background_grey", background_grey, 60.0,
            "grey of the uniform background and mean of the clutter", Range{0, 255});
  p.declare("render.clutter_seed", clutter_seed, 1, "seed of the clutter texture", Range{0, 2e9});
  p.declare("render.occlusion.fraction", occlusion_fraction, 0.0,
            "fraction of the part's image box hidden by an occluder (0: none)", Range{0, 1});
  p.declare("render.occlusion.ellipse", occlusion_ellipse, false,
            "elliptic occluder instead of a rectangle");
  p.declare("render.manufacturing_error", manufacturing_error, 0.0,
            "each plane of the part shifted by up to this, m: the part differs from its model",
            Range{0, 0.05});
  p.declare("render.seed", seed, 1,
            "seed of the noise, albedo, occluder and manufacturing error (same seed, same images)",
            Range{0, 2e9});
}

robot_sim::CellGeometry CellViewConfig::cell_geometry() const {
  robot_sim::CellGeometry cell;
  cell.camera_from_flange = pose_of(camera_from_flange_translation, camera_from_flange_rotation);
  cell.turntable = turntable_enabled;
  cell.base_from_turntable =
      pose_of(base_from_turntable_translation, base_from_turntable_rotation);
  return cell;
}

Eigen::Isometry3d CellViewConfig::turntable_from_part() const {
  return pose_of(turntable_from_part_translation, turntable_from_part_rotation);
}

scene::RenderOptions CellViewConfig::render_options() const {
  scene::RenderOptions o;
  o.supersampling = supersampling;
  o.noise_sigma = noise_sigma;
  o.blur_sigma = blur_sigma;
  o.background.textured = clutter;
  o.background.grey = background_grey;
  o.background.texture_seed = static_cast<std::uint64_t>(clutter_seed);
  o.occlusion.fraction = occlusion_fraction;
  o.occlusion.ellipse = occlusion_ellipse;
  o.manufacturing_error = manufacturing_error;
  o.seed = static_cast<std::uint64_t>(seed);
  return o;
}

geometry::CameraIntrinsics CellViewConfig::intrinsics() const {
  if (camera_info_file.empty()) return geometry::CameraIntrinsics{};
  return geometry::load_camera_info_yaml(camera_info_file);
}

}  // namespace vigor::sim
