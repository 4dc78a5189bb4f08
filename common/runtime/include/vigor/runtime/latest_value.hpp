#pragma once
// A slot holding the newest value, handed from a thread that must not block to a thread that may:
// the gateway's real-time controller-link thread posts each cycle's joint state here and a normal
// thread publishes it over DDS (a DDS write can wait on a slow or dead reader). Values the
// consumer has not taken yet are overwritten: only the newest one matters. The lock is
// priority-inheriting: a consumer of normal priority preempted while it holds it is raised to the
// poster's priority until it lets go, so the real-time poster waits for a copy, never for a
// scheduler that prefers other work.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>

#include "vigor/runtime/priority_inheriting_mutex.hpp"

namespace vigor::runtime {

template <class T>
class LatestValue {
 public:
  // Never waits for the consumer (the lock is held only to copy `value` in).
  void post(const T& value) {
    {
      std::lock_guard lock(mutex_);
      value_ = value;
      ++posted_;
    }
    ready_.notify_one();
  }
  // The newest value posted since the last take, waiting up to `timeout`; nullopt if none came
  // or close() was called.
  std::optional<T> take(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    ready_.wait_for(lock, timeout, [this] { return closed_ || value_.has_value(); });
    std::optional<T> out;
    out.swap(value_);
    if (out) ++taken_;
    return out;
  }
  void close() {
    {
      std::lock_guard lock(mutex_);
      closed_ = true;
    }
    ready_.notify_all();
  }
  // How many posted values were overwritten before anyone took them.
  uint64_t overwritten() const {
    std::lock_guard lock(mutex_);
    return posted_ - taken_ - (value_ ? 1 : 0);
  }

 private:
  mutable PriorityInheritingMutex mutex_;
  std::condition_variable_any ready_;
  std::optional<T> value_;
  bool closed_ = false;
  uint64_t posted_ = 0, taken_ = 0;
};

}  // namespace vigor::runtime
