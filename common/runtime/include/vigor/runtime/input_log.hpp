#pragma once
// What a process has heard on each of its inputs (a topic, a socket): how many samples, and when
// the first one came. The heartbeat carries it (stats `rx.NAME` and `rx_first.NAME`), so that
// the launcher, `vigor op status` and an experiment can tell whether a (re)started component is
// connected to its inputs, and since when, without knowing the component.
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "vigor/runtime/time.hpp"

namespace vigor::runtime {

class InputLog {
 public:
  // One input's counter. heard() neither locks nor allocates: a real-time thread may call it.
  class Input {
   public:
    void heard() noexcept {
      if (count_.fetch_add(1, std::memory_order_relaxed) == 0) {
        first_ns_.store(now_ns(), std::memory_order_release);
      }
    }
    uint64_t count() const noexcept { return count_.load(std::memory_order_relaxed); }
    // Wall clock (ns since the epoch) of the first sample; 0 before it.
    int64_t first_ns() const noexcept { return first_ns_.load(std::memory_order_acquire); }

   private:
    std::atomic<uint64_t> count_{0};
    std::atomic<int64_t> first_ns_{0};
  };

  // The counter of `name`, created on first use; the same one for every reader of that name,
  // and it lives as long as the log (the participant).
  Input& input(const std::string& name);

  struct Entry {
    std::string name;
    uint64_t count = 0;
    int64_t first_ns = 0;
  };
  std::vector<Entry> entries() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<Input>> inputs_;
};

}  // namespace vigor::runtime
