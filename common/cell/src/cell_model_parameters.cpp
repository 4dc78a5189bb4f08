#include "vigor/cell/cell_model_parameters.hpp"

#include <string>

#include "vigor/geometry/se3.hpp"
#include "vigor/runtime/parameters.hpp"

namespace vigor::cell {

namespace {
Eigen::Isometry3d pose_of(const std::vector<double>& t, const std::vector<double>& r) {
  return geometry::from_translation_rotvec({t[0], t[1], t[2]}, {r[0], r[1], r[2]});
}
}  // namespace

void CellModelParameters::declare(runtime::Parameters& p) {
  using runtime::Range;
  p.declare("cell.camera_from_flange.translation", camera_from_flange_translation, {0, 0.08, -0.05},
            "true eye-in-hand mount: translation of camera_from_flange, m", 3, Range{-2, 2});
  p.declare("cell.camera_from_flange.rotation", camera_from_flange_rotation, {0, 0, 0},
            "true eye-in-hand mount: rotation vector of camera_from_flange, rad", 3, Range{-4, 4});
  p.declare("cell.turntable.present", turntable_present, false,
            "a turntable carries the part (its angle is the controller's 7th axis)");
  p.declare("cell.turntable.angle", turntable_angle, 0.0, "turntable angle at start, rad",
            Range{-7, 7});
  p.declare("cell.turntable.speed", turntable_speed, 0.0,
            "turntable speed towards a requested angle, rad/s (0: steps at once)", Range{0, 10});
  p.declare("cell.turntable.base_from_turntable.translation", base_from_turntable_translation,
            {0.55, 0, 0},
            "turntable axis (without one: the part's support) in the robot base frame, m", 3,
            Range{-5, 5});
  p.declare("cell.turntable.base_from_turntable.rotation", base_from_turntable_rotation, {0, 0, 0},
            "turntable frame orientation in the base frame (its z is the axis), rad", 3,
            Range{-4, 4});
  // Default: the part's centre on the optical axis of the camera at the RX90's ready pose
  // (camera at (0.508, -0.08, 0.375) m in the base frame, looking down, its x axis along -x of
  // the base), the plate (10 mm thick) resting on the table, its long side along the image's.
  p.declare("cell.turntable_from_part.translation", turntable_from_part_translation,
            {-0.041624, -0.08, 0.01}, "the part on the turntable (or its support): translation, m",
            3, Range{-5, 5});
  p.declare("cell.turntable_from_part.rotation", turntable_from_part_rotation, {0, 0, 0},
            "the part on the turntable (or its support): rotation vector, rad", 3, Range{-4, 4});
}

CellModel CellModelParameters::model() const {
  CellModel m;
  m.camera_from_flange = pose_of(camera_from_flange_translation, camera_from_flange_rotation);
  m.turntable.present = turntable_present;
  m.turntable.base_from_turntable =
      pose_of(base_from_turntable_translation, base_from_turntable_rotation);
  m.turntable.initial_angle = turntable_angle;
  m.turntable.speed = turntable_speed;
  m.turntable_from_part = pose_of(turntable_from_part_translation, turntable_from_part_rotation);
  return m;
}

std::string first_difference(const CellModelParameters& a, const CellModelParameters& b) {
  if (a.camera_from_flange_translation != b.camera_from_flange_translation)
    return "cell.camera_from_flange.translation";
  if (a.camera_from_flange_rotation != b.camera_from_flange_rotation)
    return "cell.camera_from_flange.rotation";
  if (a.turntable_present != b.turntable_present) return "cell.turntable.present";
  if (a.turntable_angle != b.turntable_angle) return "cell.turntable.angle";
  if (a.turntable_speed != b.turntable_speed) return "cell.turntable.speed";
  if (a.base_from_turntable_translation != b.base_from_turntable_translation)
    return "cell.turntable.base_from_turntable.translation";
  if (a.base_from_turntable_rotation != b.base_from_turntable_rotation)
    return "cell.turntable.base_from_turntable.rotation";
  if (a.turntable_from_part_translation != b.turntable_from_part_translation)
    return "cell.turntable_from_part.translation";
  if (a.turntable_from_part_rotation != b.turntable_from_part_rotation)
    return "cell.turntable_from_part.rotation";
  return "";
}

}  // namespace vigor::cell
