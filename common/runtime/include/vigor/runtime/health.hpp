#pragma once
#include <mutex>
#include <string>
#include <vector>

#include "vigor/runtime/publisher.hpp"

namespace vigor::runtime {

// The heartbeat of a component on topic "health" (transient local: the launcher and late
// joiners see every component's last state). Publishes on every change of severity and when
// beat() is called (once a second by the component runtime). Every heartbeat also carries what
// the participant's inputs have heard (InputLog): `rx.NAME` samples, `rx_first.NAME` the wall
// clock of the first one in seconds since the epoch (0: none yet).
class HealthReporter {
 public:
  HealthReporter(Participant& participant, std::string component_name);

  void set(vigor::msg::Severity severity, const std::string& message);
  void set_stat(const std::string& key, double value);
  void beat();

  vigor::msg::Severity severity() const;

 private:
  void publish_locked();
  void set_stat_locked(const std::string& key, double value);

  Participant& participant_;
  Publisher<vigor::msg::Health> publisher_;
  std::string name_;
  int64_t start_ns_;
  mutable std::mutex mutex_;
  vigor::msg::Health health_;
  uint64_t seq_ = 0;
};

}  // namespace vigor::runtime
