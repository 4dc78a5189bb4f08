#pragma once
// The simulated fixed-stereo world changed by command (OP_SIM_DISPLACE), as a real cell's world
// changes under its cameras: the part set down elsewhere, the rig swung on its stand, one camera
// re-aimed. Posted from DDS's thread, validated there; applied by the render thread, which
// alone touches the RigView, at its next exposure. Shared by stereo_sim and gige_sim (source=rig),
// so that every simulated camera of one rig sees the same world.
#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "vigor/sim_camera/rig_view.hpp"

namespace vigor::sim_camera {

class WorldDisplacements {
 public:
  // The rig's camera names, the bodies besides "part" and "rig" that can be moved.
  explicit WorldDisplacements(std::vector<std::string> cameras) : cameras_(std::move(cameras)) {}

  // `what`: "part", "rig", or a camera's name; `values`: tx ty tz rx ry rz (base frame, m,
  // rotation vector): the body's pose becomes D * pose. Returns "" when queued, else why not
  // (an unknown body, not six finite values, more than 2 m or pi rad).
  std::string post(const std::string& what, const std::vector<double>& values);
  // Applies what was posted since the last call; logs each.
  void apply(RigView& view);
  // How many were applied so far (the heartbeat's `displacements`).
  std::uint64_t applied() const { return applied_; }

 private:
  const std::vector<std::string> cameras_;
  std::mutex mutex_;
  std::vector<std::pair<std::string, Eigen::Isometry3d>> pending_;
  std::atomic<std::uint64_t> applied_{0};
};

}  // namespace vigor::sim_camera
