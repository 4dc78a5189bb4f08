#include "vigor/sim_camera/joint_inbox.hpp"

#include <spdlog/spdlog.h>

namespace vigor::sim_camera {

void JointInbox::put(const std::vector<std::string>& names, const std::vector<double>& positions) {
  std::string why;
  auto joints = cell_joints_from(names, positions, &why);
  std::lock_guard lock(mutex_);
  if (!joints) {
    ++rejected_;
    if (rejected_ == 1 || rejected_ % 100 == 0) {
      spdlog::warn("{}: joint state refused ({} so far): {}", topic_, rejected_, why);
    }
    return;
  }
  latest_ = *joints;
  received_ = Clock::now();
}

std::optional<CellJoints> JointInbox::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

JointInbox::Status JointInbox::status() const {
  std::lock_guard lock(mutex_);
  return {latest_.has_value(),
          std::chrono::duration<double, std::milli>(Clock::now() - received_).count(), rejected_};
}

}  // namespace vigor::sim_camera
