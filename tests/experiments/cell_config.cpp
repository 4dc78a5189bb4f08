#include "cell_config.hpp"

#include <cstdlib>
#include <filesystem>
#include <set>
#include <vector>

#include "vigor/edge_tracker/tracker_parameters.hpp"
#include "vigor/geometry/se3.hpp"
#include "vigor/launch/launch_file.hpp"
#include "vigor/runtime/parameters.hpp"

namespace vigor::experiments {

namespace {

using runtime::ConfigError;

// The parameter arguments of one process of the launch file: `--config FILE` (a YAML file, e.g.
// the cell's world file) and `--set key=value`, in their order.
struct ParameterArgument {
  bool is_file = false;
  std::string value;
};
std::vector<ParameterArgument> parameter_arguments_of(const launch::LaunchFile& file,
                                                      const std::string& name) {
  for (const auto& p : file.processes) {
    if (p.name != name) continue;
    std::vector<ParameterArgument> args;
    for (size_t i = 0; i < p.args.size(); ++i) {
      const bool is_file = p.args[i] == "--config";
      if ((!is_file && p.args[i] != "--set") || i + 1 == p.args.size()) {
        throw ConfigError(file.path + ":" + std::to_string(p.line) + ": " + name + ": argument '" +
                          p.args[i] +
                          "' is neither --set key=value nor --config FILE (the in-process cell "
                          "takes parameters only)");
      }
      args.push_back({is_file, p.args[++i]});
    }
    return args;
  }
  throw ConfigError(file.path + ": no process named '" + name + "'");
}

// Applies `args` to `params`, skipping `--set` keys that only wire the process to DDS topics.
void apply(runtime::Parameters& params, const std::vector<ParameterArgument>& args,
           const std::set<std::string>& topic_only_keys, const std::string& where) {
  for (const auto& a : args) {
    try {
      if (a.is_file) {
        params.load_file(a.value);
        continue;
      }
      const std::string key = a.value.substr(0, a.value.find('='));
      if (topic_only_keys.count(key) || key.rfind("topics.", 0) == 0) continue;
      params.set_override(a.value);
    } catch (const ConfigError& e) {
      throw ConfigError(where + ": " + e.what());
    }
  }
}

// The gains of components/pose_servo/main.cpp (PoseServoConfig::declare), same keys and ranges.
void declare_servo_gains(runtime::Parameters& p, pose_servo::PoseServoGains& gains) {
  const pose_servo::PoseServoGains d;
  p.declare("gain.near", gains.gain_near, d.gain_near, "Gain near the goal, 1/s", {0.01, 20.0});
  p.declare("gain.far", gains.gain_far, d.gain_far, "Gain far from the goal, 1/s", {0.01, 20.0});
  p.declare("gain.error_knee", gains.error_knee, d.error_knee, "Normalised error knee",
            {1e-6, 1e6});
  p.declare("gain.translation_scale_m", gains.translation_scale_m, d.translation_scale_m,
            "Translation error counted as 1", {1e-6, 10.0});
  p.declare("gain.rotation_scale_rad", gains.rotation_scale_rad, d.rotation_scale_rad,
            "Rotation error counted as 1", {1e-6, 3.2});
  p.declare("max_linear_m_s", gains.max_linear_m_s, d.max_linear_m_s, "Velocity clamp, m/s",
            {0.0, 2.0});
  p.declare("max_angular_rad_s", gains.max_angular_rad_s, d.max_angular_rad_s,
            "Velocity clamp, rad/s", {0.0, 6.3});
  p.declare("converged.translation_m", gains.converged_translation_m, d.converged_translation_m,
            "Converged below this translation error", {0.0, 1.0});
  p.declare("converged.rotation_rad", gains.converged_rotation_rad, d.converged_rotation_rad,
            "Converged below this rotation error", {0.0, 3.2});
}

}  // namespace

CellLoopConfig load_cell_config(const std::string& launch_file) {
  // The cell file names the target file under ${VIGOR_RUN_DIR}; the loop does not write it.
  ::setenv("VIGOR_RUN_DIR", std::filesystem::temp_directory_path().c_str(), 0);
  const launch::LaunchFile file = launch::load_launch_file(launch_file, "");
  const auto where = [&](const std::string& process) { return file.path + ": " + process; };
  CellLoopConfig c;

  {
    runtime::Parameters p("robot_sim");
    c.sim.declare(p);
    apply(p, parameter_arguments_of(file, "robot_sim"), {}, where("robot_sim"));
    c.sim.validate();
  }
  {
    runtime::Parameters p("robot_gateway");
    c.gateway.declare(p);
    apply(p, parameter_arguments_of(file, "robot_gateway"), {"status_rate_hz"},
          where("robot_gateway"));
    c.gateway.validate();
  }
  {
    runtime::Parameters p("sim_camera");
    c.view.declare(p);
    p.declare("rate_hz", c.camera_rate_hz, 25.0, "frame rate", {1.0, 100.0});
    p.declare("latency_ms", c.camera_latency_ms, 0.0, "exposure-to-publish latency", {0.0, 1000.0});
    apply(p, parameter_arguments_of(file, "sim_camera"),
          {"camera_id", "frame_id", "joint_state_timeout_ms"}, where("sim_camera"));
  }
  if (const auto key = cell::first_difference(c.sim.cell, c.view.cell); !key.empty()) {
    throw ConfigError(file.path + ": robot_sim and sim_camera simulate different cells: " + key +
                      " differs (give both the same world file)");
  }
  c.cell = c.view.cell;
  {
    runtime::Parameters p("edge_tracker");
    std::string camera_info_file;
    std::vector<double> initial_pose;
    p.declare("model_file", c.tracker_model_file, "", "CAD model");
    p.declare("camera_info_file", camera_info_file, "", "camera_info YAML");
    p.declare("initial_pose", initial_pose, {}, "start pose tx ty tz rx ry rz");
    std::string joint_state_topic;
    std::vector<double> mount;
    p.declare("joint_state_topic", joint_state_topic, "", "motion prediction from the joints");
    p.declare("calibration.camera_from_flange", mount, {}, "hand-eye mount tx ty tz rx ry rz");
    edge_tracker::declare_tracker_parameters(p, c.tracker);
    apply(p, parameter_arguments_of(file, "edge_tracker"),
          {"camera_id", "image_source", "pose_topic", "command_topic"}, where("edge_tracker"));
    if (c.tracker_model_file.empty())
      throw ConfigError(where("edge_tracker") + ": model_file: required");
    if (camera_info_file.empty()) {
      throw ConfigError(where("edge_tracker") + ": camera_info_file: required");
    }
    c.tracker_intrinsics = geometry::load_camera_info_yaml(camera_info_file);
    if (!joint_state_topic.empty()) {
      if (mount.size() != 6) {
        throw ConfigError(where("edge_tracker") +
                          ": calibration.camera_from_flange: 6 numbers required with "
                          "joint_state_topic");
      }
      c.tracker_camera_from_flange = geometry::from_translation_rotvec(
          {mount[0], mount[1], mount[2]}, {mount[3], mount[4], mount[5]});
    }
    if (!initial_pose.empty()) {
      if (initial_pose.size() != 6) {
        throw ConfigError(where("edge_tracker") + ": initial_pose: expected 6 numbers or none");
      }
      c.tracker_initial_pose =
          geometry::from_translation_rotvec({initial_pose[0], initial_pose[1], initial_pose[2]},
                                            {initial_pose[3], initial_pose[4], initial_pose[5]});
    }
  }
  {
    runtime::Parameters p("pose_servo");
    declare_servo_gains(p, c.gains);
    apply(p, parameter_arguments_of(file, "pose_servo"),
          {"pose_topic", "screw_topic", "command_topic", "target_file", "model_file",
           "camera_info_file", "calibration.camera_from_flange", "pose_timeout_ms",
           "screw_deadline_ms", "idle_rate_hz"},
          where("pose_servo"));
  }
  return c;
}

}  // namespace vigor::experiments
