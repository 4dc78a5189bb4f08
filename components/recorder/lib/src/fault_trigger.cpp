#include "vigor/recorder/fault_trigger.hpp"

#include <vigor_msgs/OperatorCommand.h>
#include <vigor_msgs/RobotStatus.h>

#include <stdexcept>
#include <vigor_msgs/from_cdr.hpp>

namespace vigor::recorder {

std::optional<std::string> FaultTrigger::update(std::span<const std::uint8_t> payload) {
  msg::RobotStatus m;
  if (!msg::from_cdr(payload, m)) {
    throw std::invalid_argument(std::string("not a ") + kRobotStatusType);
  }
  State now{m.stop_reason().to_string(), m.fault_code(), m.mode() == msg::ROBOT_FAULT};
  std::optional<std::string> why;
  if (last_) {
    if (!now.stop_reason.empty() && now.stop_reason != last_->stop_reason) {
      why = "stop reason '" + now.stop_reason + "'";
    } else if (now.fault_code != 0 && now.fault_code != last_->fault_code) {
      why = "fault code " + std::to_string(now.fault_code);
    } else if (now.in_fault_mode && !last_->in_fault_mode) {
      why = "mode ROBOT_FAULT";
    }
  }
  last_ = std::move(now);
  return why;
}

std::optional<std::string> SnapshotCommandTrigger::update(std::span<const std::uint8_t> payload) {
  msg::OperatorCommand m;
  if (!msg::from_cdr(payload, m)) {
    throw std::invalid_argument(std::string("not a ") + kOperatorCommandType);
  }
  if (m.action() != msg::OP_SNAPSHOT) return std::nullopt;
  const std::string target = m.target().to_string();
  if (!target.empty() && target != own_name_) return std::nullopt;
  const std::string text = m.text().to_string();
  const std::string issuer = m.issuer().to_string();
  return "snapshot from " + (issuer.empty() ? std::string("an operator") : issuer) +
         (text.empty() ? std::string() : ": " + text);
}

}  // namespace vigor::recorder
