#pragma once
// When a snapshot is due because the robot stopped: follows the RobotStatus samples of one topic
// (robot/status) as raw CDR payloads and reports a NEW latched stop reason (a non-empty
// stop_reason that differs from the previous sample's), a new controller fault code, or the
// entry into ROBOT_FAULT. The first sample seen is the baseline: a cell that was already stopped
// when the recorder started does not trigger. No DDS.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>

namespace vigor::recorder {

inline constexpr const char* kRobotStatusType = "vigor::msg::RobotStatus";

class FaultTrigger {
 public:
  // Why this sample is a new fault ("stop reason 'watchdog'", "fault code 17", "mode
  // ROBOT_FAULT"), or nullopt. A payload that is not a RobotStatus throws std::invalid_argument.
  std::optional<std::string> update(std::span<const std::uint8_t> payload);

 private:
  struct State {
    std::string stop_reason;
    std::uint64_t fault_code = 0;
    bool in_fault_mode = false;
  };
  std::optional<State> last_;
};

inline constexpr const char* kOperatorCommandType = "vigor::msg::OperatorCommand";

// When a snapshot is asked for by the operator: an OperatorCommand OP_SNAPSHOT (`vigor op
// snapshot`) addressed to every component or to this recorder's name. No DDS.
class SnapshotCommandTrigger {
 public:
  explicit SnapshotCommandTrigger(std::string own_name) : own_name_(std::move(own_name)) {}

  // The request's reason ("snapshot from vigor op: <text>"), or nullopt for other commands. A
  // payload that is not an OperatorCommand throws std::invalid_argument.
  std::optional<std::string> update(std::span<const std::uint8_t> payload);

 private:
  std::string own_name_;
};

}  // namespace vigor::recorder
