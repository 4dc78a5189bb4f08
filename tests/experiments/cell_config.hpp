#pragma once
// The parameters of the five processes of the eye-in-hand cell, read from its launch file
// (deploy/cell-eye-in-hand.yaml): each process's `--set key=value` arguments are applied to the
// same parameter declarations the process itself uses, so that the in-process loop
// (cell_loop.hpp) runs with exactly the cell's figures. Keys that only wire a process to its DDS
// topics are skipped; any other key the loop does not know is an error naming it.

#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "vigor/cell/cell_model_parameters.hpp"
#include "vigor/robot_gateway/gateway_parameters.hpp"
#include "vigor/geometry/camera_model.hpp"
#include "vigor/robot_sim/sim_parameters.hpp"
#include "vigor/pose_servo/pose_servo_law.hpp"
#include "vigor/sim_camera/cell_view_config.hpp"
#include "vigor/edge_tracker/edge_tracker.hpp"

namespace vigor::experiments {

struct CellLoopConfig {
  // The TRUE cell (common/cell), the one object the loop renders, moves and judges against:
  // robot_sim's and sim_camera's cell.* parameters, which the launch file must give alike (an
  // error names the first key where they differ). The `cell` members of `sim` and `view` are
  // not read by the loop.
  cell::CellModelParameters cell;
  robot_sim::SimParameters sim;        // the controller: arm, cycle, noise
  robot_gateway::GatewayParameters gateway;  // its camera_from_flange is the calibration (may be off)
  sim_camera::CellViewConfig view;            // the camera's model, intrinsics and rendering
  double camera_rate_hz = 25;          // sim_camera rate_hz
  double camera_latency_ms = 0;        // sim_camera latency_ms: exposure to publication
  edge_tracker::EdgeTrackerConfig tracker;
  std::string tracker_model_file;
  geometry::CameraIntrinsics tracker_intrinsics;  // what the tracker is given (may be off)
  std::optional<Eigen::Isometry3d> tracker_initial_pose;
  // With the cell's joint_state_topic: the tracker predicts from the joints (JointMotion).
  std::optional<Eigen::Isometry3d> tracker_camera_from_flange;
  pose_servo::PoseServoGains gains;
  // Not a parameter of any process: the simulated time from a frame's publication to the servo's
  // screw reaching the gateway (tracking step ~2.5 ms CPU, DDS hops; docs/results.md).
  double pipeline_ms = 5;
};

// Reads `launch_file` (a cell file in vigor launch's format). ${VIGOR_RUN_DIR} is set to the
// temporary folder if the environment has none (the loop keeps its taught target in memory).
// Throws runtime::ConfigError / std::runtime_error naming the file, process and key.
CellLoopConfig load_cell_config(const std::string& launch_file);

}  // namespace vigor::experiments
