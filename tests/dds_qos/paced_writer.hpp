#pragma once
// A thread that calls `write` at a fixed rate and records when each call started and how long it
// took. After an overrun it continues from now rather than catching up, so a write that blocks
// shows both as a long call and as missing writes.
#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "vigor/runtime/time.hpp"

namespace vigor::test {

struct WriteRecord {
  int64_t start_ns;     // monotonic
  int64_t duration_ns;
  bool ok;
};

class PacedWriter {
 public:
  PacedWriter(std::string name, double rate_hz, std::function<bool()> write)
      : name_(std::move(name)), rate_hz_(rate_hz), write_(std::move(write)) {}
  ~PacedWriter() { stop(); }

  void start() {
    running_ = true;
    thread_ = std::thread([this] { loop(); });
  }
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }
  // Valid after stop().
  const std::vector<WriteRecord>& records() const { return records_; }
  const std::string& name() const { return name_; }
  double rate_hz() const { return rate_hz_; }

 private:
  void loop() {
    using Clock = std::chrono::steady_clock;
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(1.0 / rate_hz_));
    auto next = Clock::now();
    while (running_) {
      const int64_t start = runtime::monotonic_ns();
      const bool ok = write_();
      records_.push_back({start, runtime::monotonic_ns() - start, ok});
      next += period;
      const auto now = Clock::now();
      if (next < now) {
        next = now;
      } else {
        std::this_thread::sleep_until(next);
      }
    }
  }

  std::string name_;
  double rate_hz_;
  std::function<bool()> write_;
  std::atomic<bool> running_{false};
  std::thread thread_;
  std::vector<WriteRecord> records_;
};

}  // namespace vigor::test
