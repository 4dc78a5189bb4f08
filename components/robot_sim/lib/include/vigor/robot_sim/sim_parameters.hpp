#pragma once
// Every parameter of robot_sim, declared once with default, description and range
// (robot_sim --print-config lists them as a YAML file).

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vigor/cell/cell_model_parameters.hpp"
#include "vigor/kinematics/types.hpp"
#include "vigor/robot_sim/arm_simulator.hpp"
#include "vigor/runtime/parameters.hpp"

namespace vigor::robot_sim {

struct SimParameters {
  std::string name;
  std::string address;  // to listen on
  int port = 0;         // 0: any free port (printed at start)
  double cycle_ms = 4;
  int watchdog_missed_cycles = 5;
  int rearm_fresh_cycles = 5;
  double command_latency_ms = 0;
  double speed_scale = 1;                  // fraction of the nominal joint speed limits
  std::vector<double> acceleration_limit;  // rad/s^2 per joint
  std::vector<double> stop_deceleration;   // rad/s^2 per joint, the watchdog's stop
  double encoder_noise = 0;                // rad, standard deviation
  int noise_seed = 1;
  std::vector<double> initial_joints;  // rad
  cell::CellModelParameters cell;      // the world it simulates (the turntable is its 7th axis)
  std::string csv_log;                 // "" = no log

  // Binds every field to `params` (defaults applied at once).
  void declare(runtime::Parameters& params);
  // Cross-field checks the per-key ranges cannot express; throws runtime::ConfigError.
  void validate() const;

  kinematics::JointVector initial_q() const;
  kinematics::JointVector acceleration() const;
  kinematics::JointVector deceleration() const;
  // What robot_sim builds from them (also the in-process cell of the experiments).
  ArmSimulatorConfig simulator() const;
};

}  // namespace vigor::robot_sim
