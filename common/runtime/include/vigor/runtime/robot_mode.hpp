#pragma once
// The one spelling of a robot mode for people (logs, Health, `vigor op status`, plots): the
// RobotMode enumerator of idl/vigor_msgs/RobotStatus.idl without its ROBOT_ prefix. It takes the
// mode's value, not the generated enum, and includes no generated code, so that the gateway's
// core (which has no DDS) names its modes with it too. robot_gateway's main.cpp checks at compile
// time that this list and the generated enum agree.
#include <array>
#include <cstdint>
#include <string>

namespace vigor::runtime {

// In RobotMode enumerator order.
inline constexpr std::array<const char*, 7> kRobotModeNames = {
    "DISCONNECTED", "DISARMED", "ARMED", "STOPPING", "JOGGING", "MOVING", "FAULT"};

// "DISARMED" for ROBOT_DISARMED; "mode 9" for a value this build does not know (a newer sender,
// a corrupt recording).
inline std::string robot_mode_name(int64_t mode) {
  if (mode >= 0 && mode < static_cast<int64_t>(kRobotModeNames.size())) {
    return kRobotModeNames[static_cast<std::size_t>(mode)];
  }
  return "mode " + std::to_string(mode);
}

}  // namespace vigor::runtime
