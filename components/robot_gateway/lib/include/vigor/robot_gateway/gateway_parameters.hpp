#pragma once
// Every parameter of the robot gateway, declared once with default, description and range.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "vigor/kinematics/types.hpp"
#include "vigor/runtime/parameters.hpp"

namespace vigor::robot_gateway {

// The frame ids a VelocityScrew may carry (screw.frame_id picks one per cell).
inline constexpr const char* kCameraFrame = "camera";  // eye-in-hand camera's body twist
inline constexpr const char* kBaseFrame = "base";      // spatial twist [V_R Omega_R], base axes

struct GatewayParameters {
  // Controller link
  std::string controller_host;
  int controller_port = 0;
  double connect_timeout_ms = 0;
  double backoff_initial_ms = 0;
  double backoff_max_ms = 0;
  double state_timeout_ms = 0;  // no State for this long: the link is treated as lost
  int realtime_priority = 0;    // SCHED_FIFO of the controller link's thread (0: normal)
  // Screw input
  std::string screw_frame;                             // the only frame id accepted: kCameraFrame or kBaseFrame
  double deadline_ms = 0;                              // hold the last screw this long, then stop
  double max_round_trip_ms = 0;                        // older screws latch a stop; 0: not checked
  double refuse_linear = 0;                            // m/s: a screw faster than this is refused
  double refuse_angular = 0;                           // rad/s
  std::vector<double> camera_from_flange_translation;  // m, calibration (paper §2.6)
  std::vector<double> camera_from_flange_rotation;     // rad, rotation vector
  // Motion limits
  double max_linear = 0;                      // m/s, Cartesian saturation of the flange twist
  double max_angular = 0;                     // rad/s
  double joint_speed_fraction = 0;            // of the RX90's nominal joint speeds
  std::vector<double> acceleration;           // rad/s^2 per joint
  std::vector<double> stop_deceleration;      // rad/s^2 per joint (controlled stops)
  double joint_limit_slow_margin = 0;         // rad from a limit: start slowing
  double joint_limit_halt_margin = 0;         // rad from a limit: halt
  double singularity_slow = 0;                // Jacobian condition number: start slowing
  double singularity_halt = 0;                // ... halt
  double singularity_leaving_multiplier = 0;  // thresholds x this when moving away
  double dls_epsilon = 0;                     // damping starts when sigma_min < epsilon
  double dls_lambda_max = 0;                  // damping at sigma_min = 0
  // Operator motions
  double jog_joint_speed = 0;  // rad/s
  double jog_linear = 0;       // m/s
  double jog_angular = 0;      // rad/s
  double jog_deadman_ms = 0;
  double move_speed_fraction = 0;    // of the gateway's joint speed limits
  double move_acceleration = 0;      // rad/s^2
  double move_position_gain = 0;     // 1/s, tracking of the trapezoid
  double move_tolerance = 0;         // rad, arrival
  double move_settle_timeout_s = 0;  // after the trapezoid ends
  // Guards that tests may switch off one by one (a warning is logged when any is off)
  bool guard_velocity = true;
  bool guard_acceleration = true;
  bool guard_joint_limits = true;
  bool guard_singularity = true;
  bool guard_deadline = true;

  void declare(runtime::Parameters& params);
  void validate() const;  // cross-field checks; throws runtime::ConfigError

  Eigen::Isometry3d calibrated_camera_from_flange() const;  // what the gateway believes
  kinematics::JointVector acceleration_limits() const;
  kinematics::JointVector stop_decelerations() const;
};

// The defaults, already validated (for tests and tools).
GatewayParameters default_gateway_parameters();

}  // namespace vigor::robot_gateway
