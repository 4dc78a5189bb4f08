#pragma once
// A robot_sim controller in a thread of the test, on an ephemeral loopback port, and a bare
// protocol client to talk to it.

#include <atomic>
#include <chrono>
#include <optional>
#include <thread>

#include "vigor/controller_link/connection.hpp"
#include "vigor/robot_sim/controller_server.hpp"

namespace vigor::robot_sim::testing {

inline SimParameters quiet_parameters() {
  SimParameters p;
  runtime::Parameters params("robot_sim_test");
  p.declare(params);
  params.set_override("link.port=0");
  params.set_override("encoder_noise=0");
  return p;  // the copy leaves `params` bound to the old fields, which is fine: it dies here
}

class SimThread {
 public:
  explicit SimThread(const SimParameters& p)
      : server_(p), thread_([this] { server_.run(stop_); }) {}
  ~SimThread() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  ControllerServer& server() { return server_; }
  uint16_t port() const { return server_.port(); }

 private:
  std::atomic<bool> stop_{false};
  ControllerServer server_;
  std::thread thread_;
};

class TestClient {
 public:
  explicit TestClient(uint16_t port)
      : connection_(controller_link::connect_tcp("127.0.0.1", port, std::chrono::milliseconds(1000)),
                    "robot_sim") {}

  // The next State (other messages skipped), waiting up to `timeout`.
  std::optional<std::pair<uint64_t, controller_link::State>> next_state(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(500)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline && connection_.open()) {
      if (queue_.empty()) {
        for (auto& m : connection_.receive(std::chrono::milliseconds(5))) queue_.push_back(m);
      }
      while (!queue_.empty()) {
        controller_link::Message m = queue_.front();
        queue_.erase(queue_.begin());
        if (const auto* s = std::get_if<controller_link::State>(&m.payload))
          return std::make_pair(m.sequence, *s);
      }
    }
    return std::nullopt;
  }

  // The newest State that has arrived (older ones dropped), waiting up to `timeout` for one.
  std::optional<std::pair<uint64_t, controller_link::State>> latest_state(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(500)) {
    auto s = next_state(timeout);
    if (!s) return s;
    for (auto& m : connection_.receive(std::chrono::milliseconds(0))) queue_.push_back(m);
    while (!queue_.empty()) {
      if (const auto* st = std::get_if<controller_link::State>(&queue_.front().payload)) {
        s = std::make_pair(queue_.front().sequence, *st);
      }
      queue_.erase(queue_.begin());
    }
    return s;
  }

  void answer(uint64_t state_sequence, const controller_link::JointArray& v, uint32_t flags = 0) {
    controller_link::Command c;
    c.state_sequence = state_sequence;
    c.velocity = v;
    c.flags = flags;
    connection_.send(c);
  }

  controller_link::Connection& connection() { return connection_; }

 private:
  controller_link::Connection connection_;
  std::vector<controller_link::Message> queue_;
};

inline controller_link::JointArray joint1(double v) { return {v, 0, 0, 0, 0, 0}; }

}  // namespace vigor::robot_sim::testing
