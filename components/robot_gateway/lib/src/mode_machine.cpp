#include "vigor/robot_gateway/mode_machine.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "vigor/robot_gateway/motion_guards.hpp"
#include "vigor/runtime/robot_mode.hpp"

namespace vigor::robot_gateway {

using controller_link::ControllerStatus;

namespace {
constexpr Nanoseconds kRearmTimeout = std::chrono::seconds(2);

bool halted(ControllerStatus s) {
  return s == ControllerStatus::kStopping || s == ControllerStatus::kFaulted;
}
}  // namespace

std::string to_string(Mode mode) { return runtime::robot_mode_name(static_cast<int64_t>(mode)); }

std::string describe_controller_faults(uint32_t f) {
  std::string s;
  auto add = [&](uint32_t bit, const char* name) {
    if (f & bit) s += (s.empty() ? "" : ", ") + std::string(name);
  };
  add(controller_link::fault::kWatchdog, "watchdog (commands missing or late)");
  add(controller_link::fault::kClientLost, "client lost");
  add(controller_link::fault::kProtocolError, "protocol error");
  add(controller_link::fault::kJointLimit, "joint at its position limit");
  add(controller_link::fault::kSpeedClamped, "speed clamped");
  add(controller_link::fault::kAccelClamped, "acceleration clamped");
  return s.empty() ? "none" : s;
}

Source ModeMachine::source() const {
  switch (mode_) {
    case Mode::kArmed:
      return Source::kScrew;
    case Mode::kJogging:
      return Source::kJog;
    case Mode::kMoving:
      return Source::kMoveTo;
    case Mode::kStopping:
      return Source::kStopRamp;
    case Mode::kDisconnected:
    case Mode::kDisarmed:
    case Mode::kFault:
      break;
  }
  return Source::kNone;
}

bool ModeMachine::moving() const { return source() != Source::kNone; }

std::string ModeMachine::refusal(Mode motion) const {
  if (motion == Mode::kArmed && mode_ == Mode::kArmed) return "";
  if (!connected_) return "the controller is not connected";
  if (!stop_reason_.empty()) return "a stop is latched (clear it first): " + stop_reason_;
  if (!have_state_) return "no controller State yet";
  if (rearming_) return "the controller is being re-armed";
  if (controller_status_ != ControllerStatus::kRunning &&
      controller_status_ != ControllerStatus::kWaiting) {
    return "the controller is " + controller_link::to_string(controller_status_);
  }
  switch (motion) {
    case Mode::kArmed:
      if (mode_ != Mode::kDisarmed) return "cannot arm while " + to_string(mode_);
      break;
    case Mode::kJogging:  // a jog request while jogging holds the deadman
      if (mode_ != Mode::kDisarmed && mode_ != Mode::kJogging) {
        return "cannot jog while " + to_string(mode_);
      }
      break;
    case Mode::kMoving:
      if (mode_ != Mode::kDisarmed) return "cannot move while " + to_string(mode_);
      break;
    default:
      return to_string(motion) + " is not a motion an operator starts";
  }
  return "";
}

bool ModeMachine::start(Mode motion) {
  if (mode_ == motion) return false;
  mode_ = motion;
  return true;
}

Transition ModeMachine::begin_stop(Mode after) {
  if (after == Mode::kFault || !stop_reason_.empty()) after = Mode::kFault;
  if (!connected_) {
    mode_ = Mode::kDisconnected;
    return {};
  }
  if (mode_ == Mode::kStopping) {  // already ramping down: only what follows may change
    if (after == Mode::kFault) after_stop_ = Mode::kFault;
    return {};
  }
  if (!moving()) {
    mode_ = after;
    return {};
  }
  mode_ = Mode::kStopping;
  after_stop_ = after;
  return {.start_ramp = true};
}

Transition ModeMachine::disarm() {
  if (!moving()) return {};
  const Transition t = begin_stop(Mode::kDisarmed);
  spdlog::info("robot_gateway: disarmed ({})", to_string(mode_));
  return t;
}

Transition ModeMachine::latch(const std::string& reason, uint32_t limit_bits) {
  if (stop_reason_.empty()) {
    stop_reason_ = reason;
    spdlog::error("robot_gateway: stop latched: {}", reason);
  }
  stop_limit_bits_ |= limit_bits;
  return begin_stop(Mode::kFault);
}

Transition ModeMachine::screw_refused(const std::string& reason) {
  if (mode_ != Mode::kArmed) return {};
  return latch("refused screw while armed: " + reason);
}

Outcome ModeMachine::clear(bool arm_at_rest, Nanoseconds now) {
  if (moving()) return {Outcome::kRefused, "the arm is " + to_string(mode_)};
  if (have_state_ && !arm_at_rest) return {Outcome::kRefused, "the arm is still moving"};
  if (!stop_reason_.empty()) spdlog::info("robot_gateway: cleared: {}", stop_reason_);
  stop_reason_.clear();
  stop_limit_bits_ = 0;
  if (connected_) mode_ = Mode::kDisarmed;
  if (connected_ && halted(controller_status_)) {
    rearming_ = true;
    rearm_deadline_ = now + kRearmTimeout;
    spdlog::info("robot_gateway: re-arming the controller");
  }
  return {};
}

Transition ModeMachine::on_event(const MotionReport& report) {
  switch (report.event) {
    case MotionEvent::kNone:
      return {};
    case MotionEvent::kDeadlineMissed:
      return latch(report.detail, limit::kDeadline);
    case MotionEvent::kNotArrived:
      return latch(report.detail);
    case MotionEvent::kDeadmanReleased:
      spdlog::info("robot_gateway: jog released (deadman)");
      return begin_stop(Mode::kDisarmed);
    case MotionEvent::kArrived:
      spdlog::info("robot_gateway: move-to arrived");
      mode_ = Mode::kDisarmed;
      return {};
    case MotionEvent::kAtRest:
      if (mode_ == Mode::kStopping) mode_ = after_stop_;
      return {};
  }
  return {};
}

void ModeMachine::on_connected() {
  connected_ = true;
  have_state_ = false;
  rearming_ = false;
  mode_ = stop_reason_.empty() ? Mode::kDisarmed : Mode::kFault;
  spdlog::info("robot_gateway: controller connected ({})", to_string(mode_));
}

Transition ModeMachine::on_disconnected(const std::string& reason) {
  if (!connected_) return {};
  if (moving()) (void)latch("controller link lost: " + reason);  // the mode is set just below
  connected_ = false;
  have_state_ = false;
  rearming_ = false;
  mode_ = Mode::kDisconnected;
  spdlog::warn("robot_gateway: controller link lost: {}", reason);
  return {.command_void = true};
}

Transition ModeMachine::on_controller_state(ControllerStatus status, uint32_t faults,
                                            Nanoseconds now) {
  have_state_ = true;
  controller_status_ = status;
  controller_faults_ = faults;
  // The controller stopped by itself: our commands are ignored until it is re-armed.
  const bool stopped = halted(status);
  if (stopped && !rearming_) {
    (void)latch("controller stopped: " + describe_controller_faults(faults));
    mode_ = Mode::kFault;  // the controller ramps the arm down itself
    return {.command_void = true};
  }
  if (rearming_ && !stopped) {
    rearming_ = false;
    spdlog::info("robot_gateway: controller re-armed");
  } else if (rearming_ && now > rearm_deadline_) {
    rearming_ = false;
    return latch("the controller did not re-arm within 2 s: " + describe_controller_faults(faults));
  }
  return {};
}

}  // namespace vigor::robot_gateway
