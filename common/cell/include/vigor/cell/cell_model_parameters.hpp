#pragma once
// The cell model as parameters, declared once (keys `cell.*`, defaults and ranges here). Every
// simulator of the cell declares these same keys and reads one world file
// (deploy/config/eye-in-hand-cell.yaml): `--print-config` of robot_sim or sim_camera lists them.

#include <string>
#include <vector>

#include "vigor/cell/cell_model.hpp"

namespace vigor::runtime {
class Parameters;
}

namespace vigor::cell {

struct CellModelParameters {
  std::vector<double> camera_from_flange_translation;  // m
  std::vector<double> camera_from_flange_rotation;     // rotation vector, rad
  bool turntable_present = false;
  double turntable_angle = 0;  // rad, at start
  double turntable_speed = 0;  // rad/s
  std::vector<double> base_from_turntable_translation;
  std::vector<double> base_from_turntable_rotation;
  std::vector<double> turntable_from_part_translation;
  std::vector<double> turntable_from_part_rotation;

  // Binds every field to `p` (defaults applied at once).
  void declare(runtime::Parameters& p);
  CellModel model() const;
};

// The first key whose value differs between `a` and `b` ("" if none): two processes that
// simulate one cell must agree on it.
std::string first_difference(const CellModelParameters& a, const CellModelParameters& b);

}  // namespace vigor::cell
