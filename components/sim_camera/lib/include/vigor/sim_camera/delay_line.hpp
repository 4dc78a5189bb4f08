#pragma once
// Releases items at their due time on a thread of its own: the simulated camera's
// exposure-to-publish latency. A thread waiting on the exact due time, not a timer tick, so the
// delay is not quantised to a timer period.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace vigor::sim_camera {

template <class T>
class DelayLine {
 public:
  using Clock = std::chrono::steady_clock;
  using Handler = std::function<void(T&)>;

  // At most `capacity` items wait; pushing more drops the oldest (counted in dropped()).
  explicit DelayLine(Handler handler, std::size_t capacity = 64)
      : handler_(std::move(handler)), capacity_(capacity), thread_([this] { run(); }) {}
  ~DelayLine() { stop(); }
  DelayLine(const DelayLine&) = delete;
  DelayLine& operator=(const DelayLine&) = delete;

  // Items are released in push order; `due` should not decrease from one push to the next (a
  // constant latency after increasing exposure times), otherwise a later item waits for an
  // earlier one's due time.
  void push(Clock::time_point due, T item) {
    {
      std::lock_guard lock(mutex_);
      if (stopping_) return;
      if (queue_.size() >= capacity_) {
        queue_.pop_front();
        ++dropped_;
      }
      queue_.emplace_back(due, std::move(item));
    }
    changed_.notify_one();
  }

  // Stops the thread; items not yet due are dropped. Idempotent.
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_one();
    if (thread_.joinable()) thread_.join();
  }

  std::size_t pending() const {
    std::lock_guard lock(mutex_);
    return queue_.size();
  }
  std::uint64_t dropped() const {
    std::lock_guard lock(mutex_);
    return dropped_;
  }

 private:
  void run() {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      if (queue_.empty()) {
        changed_.wait(lock);
        continue;
      }
      const auto due = queue_.front().first;
      if (Clock::now() < due) {
        changed_.wait_until(lock, due);
        continue;
      }
      T item = std::move(queue_.front().second);
      queue_.pop_front();
      lock.unlock();
      handler_(item);
      lock.lock();
    }
  }

  Handler handler_;
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<Clock::time_point, T>> queue_;
  bool stopping_ = false;
  std::uint64_t dropped_ = 0;
  std::thread thread_;  // last: starts once everything above exists
};

}  // namespace vigor::sim_camera
