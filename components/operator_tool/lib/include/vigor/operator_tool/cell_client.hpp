#pragma once
// A running cell as an operator program sees it (the demos, vigor calibrate-rig): it sends
// operator commands, and keeps the latest joint state, robot status and every component's
// health statistics ("<component>.<key>").
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vigor/kinematics/types.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"

namespace vigor::operator_tool {

class CellClient {
 public:
  // `issuer` names this program in the commands it sends.
  CellClient(runtime::Participant& p, std::string issuer);

  void send(msg::OperatorAction action, const std::string& target,
            const std::vector<double>& values = {}, const std::string& text = "");
  std::optional<kinematics::JointVector> joints();
  std::optional<msg::RobotMode> mode();
  std::string stop_reason();
  // A component's health statistic, `fallback` until one arrived.
  double stat(const std::string& key, double fallback = -1);
  std::string message(const std::string& component);
  int command_readers() const { return commands_.matched(); }

 private:
  std::string issuer_;
  std::mutex mutex_;
  kinematics::JointVector q_ = kinematics::JointVector::Zero();
  bool have_q_ = false;
  std::optional<msg::RobotStatus> status_msg_;
  std::map<std::string, double> stats_;
  std::map<std::string, std::string> messages_;
  uint64_t seq_ = 0;
  runtime::Publisher<msg::OperatorCommand> commands_;
  runtime::Subscriber<msg::JointState> joints_;
  runtime::Subscriber<msg::RobotStatus> status_;
  runtime::Subscriber<msg::Health> health_;
};

// Waits until `done` holds, polling every 20 ms; false on timeout (logged as an error) or a stop
// request (SIGINT/SIGTERM).
bool wait_until(const std::string& what, double timeout_s, const std::function<bool()>& done);

}  // namespace vigor::operator_tool
