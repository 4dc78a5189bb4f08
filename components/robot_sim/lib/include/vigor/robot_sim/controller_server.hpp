#pragma once
// robot_sim's controller: a TCP server for one client (the gateway) running the fixed control
// cycle. Each cycle, at an absolute time (clock_nanosleep on CLOCK_MONOTONIC, so the period does
// not drift with the work done): take what the client sent, judge whether the Command for the
// previous State came in time, step the arm, send the new State, log the cycle.
// docs/controller-protocol.md describes the link and the watchdog.

#include <atomic>
#include <cstdint>
#include <deque>
#include <fstream>
#include <memory>
#include <mutex>

#include "vigor/cell/turntable_drive.hpp"
#include "vigor/kinematics/arm_model.hpp"
#include "vigor/controller_link/connection.hpp"
#include "vigor/robot_sim/arm_simulator.hpp"
#include "vigor/robot_sim/sim_parameters.hpp"

namespace vigor::robot_sim {

struct ControllerSnapshot {
  uint64_t cycle_index = 0;
  uint64_t cycle_time_ns = 0;
  controller_link::ControllerStatus status = controller_link::ControllerStatus::kWaiting;
  uint32_t faults = 0;
  kinematics::JointVector position = kinematics::JointVector::Zero();  // true
  kinematics::JointVector velocity = kinematics::JointVector::Zero();
  double turntable_angle = 0;
  bool client_connected = false;
  uint64_t cycles_run = 0;        // cycles executed (cycle_index also counts skipped slots)
  uint64_t commands_on_time = 0;  // Commands that echoed the latest State in time
  uint64_t late_commands = 0;     // commands that echoed an older State
  uint64_t missed_cycles = 0;     // cycles with a client whose previous State went unanswered
  uint64_t overruns = 0;          // wake-ups more than one period late (their lost slots are
                                  // skipped: cycle_index counts slots, not cycles run)
};

class ControllerServer {
 public:
  // Validates the parameters and binds the listening socket; throws on failure.
  explicit ControllerServer(const SimParameters& params);
  ~ControllerServer();

  uint16_t port() const { return port_; }

  // Runs control cycles until `stop` becomes true (checked every cycle).
  void run(const std::atomic<bool>& stop);

  ControllerSnapshot snapshot() const;

 private:
  struct PendingCommand {
    uint64_t due_ns;
    kinematics::JointVector velocity;
    uint64_t echo;
  };
  void cycle(uint64_t now_ns, double dt);
  void accept_client();
  CycleInput read_client(uint64_t now_ns);
  void log_cycle(uint64_t now_ns);

  SimParameters params_;
  kinematics::ArmModel arm_;
  ArmSimulator sim_;
  cell::TurntableDrive turntable_;
  controller_link::Socket listener_;
  uint16_t port_ = 0;
  controller_link::Connection client_;
  bool lost_on_send_ = false;
  uint64_t last_state_sequence_ = 0;
  std::deque<PendingCommand> pending_;
  uint64_t cycle_index_ = 0;
  uint64_t late_commands_ = 0;
  uint64_t on_time_commands_ = 0;
  uint64_t missed_cycles_ = 0;
  uint64_t cycles_run_ = 0;
  uint64_t overruns_ = 0;
  std::unique_ptr<std::ofstream> csv_;
  mutable std::mutex snapshot_mutex_;
  ControllerSnapshot snapshot_;
};

}  // namespace vigor::robot_sim
