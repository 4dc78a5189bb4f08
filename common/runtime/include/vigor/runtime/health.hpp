#pragma once
#include <mutex>
#include <string>
#include <vector>

#include "vigor/runtime/publisher.hpp"

namespace vigor::runtime {

// The heartbeat of a component on topic "health" (transient local: the launcher and late
// joiners see every component's last state). Publishes on every change of severity and when
// beat() is called (once a second by the component runtime).
class HealthReporter {
 public:
  HealthReporter(Participant& participant, std::string component_name);

  void set(vigor::msg::Severity severity, const std::string& message);
  void set_stat(const std::string& key, double value);
  void beat();

  vigor::msg::Severity severity() const;

 private:
  void publish_locked();

  Publisher<vigor::msg::Health> publisher_;
  std::string name_;
  int64_t start_ns_;
  mutable std::mutex mutex_;
  vigor::msg::Health health_;
  uint64_t seq_ = 0;
};

}  // namespace vigor::runtime
