#include "vigor/sim_camera/exposure_clock.hpp"

#include <exception>

namespace vigor::sim_camera {

ExposureClock::ExposureClock(Clock::duration period, std::function<void()> expose,
                             std::function<void(const std::string&)> on_error)
    : period_(period),
      expose_(std::move(expose)),
      on_error_(std::move(on_error)),
      thread_([this] { run(); }) {}

ExposureClock::~ExposureClock() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ExposureClock::run() {
  auto next = Clock::now();
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    next += period_;
    if (changed_.wait_until(lock, next, [this] { return stopping_; })) break;
    if (Clock::now() - next > period_) next = Clock::now();
    lock.unlock();
    try {
      expose_();
    } catch (const std::exception& e) {
      on_error_(e.what());
    }
    lock.lock();
  }
}

}  // namespace vigor::sim_camera
