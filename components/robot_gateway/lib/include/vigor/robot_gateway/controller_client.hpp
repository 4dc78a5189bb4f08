#pragma once
// The gateway's end of the controller link: connects (with doubling back-off between failed
// attempts), answers every State with the Command GatewayCore computes, and treats a closed
// connection, a refused frame or a silence longer than controller.state_timeout_ms as a lost
// link (the core then latches a stop if the arm was commanded to move, and stays disarmed after
// the reconnection). Only the newest State of a burst is answered: older ones are already late.

#include <atomic>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "vigor/runtime/priority_inheriting_mutex.hpp"
#include "vigor/robot_gateway/answer_latency.hpp"
#include "vigor/robot_gateway/gateway_core.hpp"
#include "vigor/controller_link/connection.hpp"

namespace vigor::robot_gateway {

class ControllerClient {
 public:
  // Called after each answered State (from the client's thread), e.g. to publish JointState
  // and RobotStatus.
  using CycleObserver = std::function<void(const GatewayJointState&, const GatewayStatus&)>;

  ControllerClient(GatewayCore& core, const GatewayParameters& params);
  ~ControllerClient();  // stops the thread

  void start();
  void stop();
  void set_cycle_observer(CycleObserver observer);

  // Forwarded to the controller (its turntable) at the next opportunity.
  void request_turntable(double angle);

  uint64_t connections() const { return connections_.load(); }
  uint64_t states_answered() const { return answered_.load(); }
  // State (cycle start, the controller's clock) to Command sent: see AnswerLatency.
  const AnswerLatency& answer_latency() const { return answer_latency_; }
  // States left unanswered because a newer one had arrived with them (a burst after a stall).
  uint64_t states_skipped() const { return states_skipped_.load(); }
  // The longest time the link loop took to come round since the start, ns (poll waits 2 ms).
  int64_t loop_gap_max_ns() const { return loop_gap_max_ns_.load(); }

 private:
  void run();
  void session(controller_link::Connection& connection);
  bool sleep_unless_stopped(Nanoseconds d);

  GatewayCore& core_;
  const GatewayParameters params_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  runtime::PriorityInheritingMutex mutex_;  // shared with the real-time link thread
  CycleObserver observer_;
  std::optional<double> turntable_;
  std::atomic<uint64_t> connections_{0};
  std::atomic<uint64_t> answered_{0};
  AnswerLatency answer_latency_;
  std::atomic<uint64_t> states_skipped_{0};
  std::atomic<int64_t> loop_gap_max_ns_{0};
};

}  // namespace vigor::robot_gateway
