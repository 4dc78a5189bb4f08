#pragma once
// A simulated camera's shutter: calls `expose` on a thread of its own at fixed instants, one
// period apart. An exposure that overruns skips the instants it missed (a real camera drops
// frames); it never bursts to catch up. What `expose` throws goes to `on_error`; the clock goes on.
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace vigor::sim_camera {

class ExposureClock {
 public:
  using Clock = std::chrono::steady_clock;
  ExposureClock(Clock::duration period, std::function<void()> expose,
                std::function<void(const std::string&)> on_error);
  ~ExposureClock();  // stops and joins
  ExposureClock(const ExposureClock&) = delete;
  ExposureClock& operator=(const ExposureClock&) = delete;

 private:
  void run();

  const Clock::duration period_;
  std::function<void()> expose_;
  std::function<void(const std::string&)> on_error_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool stopping_ = false;
  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace vigor::sim_camera
