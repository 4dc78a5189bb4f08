#include "vigor/runtime/health.hpp"

#include <unistd.h>

#include "vigor/runtime/time.hpp"

namespace vigor::runtime {

HealthReporter::HealthReporter(Participant& participant, std::string component_name)
    : participant_(participant),
      publisher_(participant, "health", QosKind::kLatched),
      name_(std::move(component_name)),
      start_ns_(monotonic_ns()) {
  health_.name(name_);
  health_.pid(static_cast<uint32_t>(getpid()));
  health_.severity(vigor::msg::HEALTH_OK);
  health_.header().frame_id(name_);
}

void HealthReporter::set(vigor::msg::Severity severity, const std::string& message) {
  std::lock_guard lock(mutex_);
  const bool changed = severity != health_.severity() || message != health_.message();
  health_.severity(severity);
  health_.message(message.substr(0, 255));
  if (changed) publish_locked();
}

void HealthReporter::set_stat(const std::string& key, double value) {
  std::lock_guard lock(mutex_);
  set_stat_locked(key, value);
}

void HealthReporter::set_stat_locked(const std::string& key, double value) {
  auto& stats = health_.stats();
  for (auto& kv : stats) {
    if (kv.key() == key) {
      kv.value(value);
      return;
    }
  }
  if (stats.size() >= 32) return;
  vigor::msg::KeyValue kv;
  kv.key(key.substr(0, 47));
  kv.value(value);
  stats.push_back(kv);
}

void HealthReporter::beat() {
  std::lock_guard lock(mutex_);
  publish_locked();
}

vigor::msg::Severity HealthReporter::severity() const {
  std::lock_guard lock(mutex_);
  return health_.severity();
}

void HealthReporter::publish_locked() {
  for (const auto& input : participant_.inputs().entries()) {
    set_stat_locked("rx." + input.name, static_cast<double>(input.count));
    set_stat_locked("rx_first." + input.name, static_cast<double>(input.first_ns) * 1e-9);
  }
  health_.header().stamp_ns(now_ns());
  health_.header().seq(++seq_);
  health_.uptime_s(static_cast<double>(monotonic_ns() - start_ns_) * 1e-9);
  publisher_.publish(health_);
}

}  // namespace vigor::runtime
