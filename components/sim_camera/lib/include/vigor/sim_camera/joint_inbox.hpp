#pragma once
// The latest robot/joint_state a simulated camera renders from, written on DDS's thread and read
// on the camera's: validated (cell_joints_from), refused ones counted and logged now and then,
// its age known for the heartbeat.
#include <chrono>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vigor/sim_camera/eye_in_hand_view.hpp"

namespace vigor::sim_camera {

class JointInbox {
 public:
  using Clock = std::chrono::steady_clock;
  explicit JointInbox(std::string topic) : topic_(std::move(topic)) {}

  void put(const std::vector<std::string>& names, const std::vector<double>& positions);
  std::optional<CellJoints> latest() const;

  struct Status {
    bool have = false;
    double age_ms = 0;
    std::uint64_t rejected = 0;
  };
  Status status() const;

 private:
  const std::string topic_;
  mutable std::mutex mutex_;
  std::optional<CellJoints> latest_;
  Clock::time_point received_{};
  std::uint64_t rejected_ = 0;
};

}  // namespace vigor::sim_camera
