#include "vigor/operator_tool/cell_client.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/time.hpp"

namespace vigor::operator_tool {

using runtime::QosKind;

CellClient::CellClient(runtime::Participant& p, std::string issuer)
    : issuer_(std::move(issuer)),
      commands_(p, "operator/command", QosKind::kEvent),
      joints_(p, "robot/joint_state", QosKind::kState,
              [this](const msg::JointState& m, const runtime::SampleMeta&) {
                if (m.position().size() < 6) return;
                std::lock_guard lock(mutex_);
                for (int i = 0; i < 6; ++i) q_(i) = m.position()[static_cast<std::size_t>(i)];
                have_q_ = true;
              }),
      status_(p, "robot/status", QosKind::kLatched,
              [this](const msg::RobotStatus& m, const runtime::SampleMeta&) {
                std::lock_guard lock(mutex_);
                status_msg_ = m;
              }),
      health_(p, "health", QosKind::kLatched,
              [this](const msg::Health& m, const runtime::SampleMeta&) {
                std::lock_guard lock(mutex_);
                for (const auto& kv : m.stats()) {
                  stats_[m.name().to_string() + "." + kv.key().to_string()] = kv.value();
                }
                messages_[m.name().to_string()] = m.message().to_string();
              }) {}

void CellClient::send(msg::OperatorAction action, const std::string& target,
                      const std::vector<double>& values, const std::string& text) {
  msg::OperatorCommand c;
  c.header().stamp_ns(runtime::now_ns());
  c.header().seq(++seq_);
  c.target(target);
  c.action(action);
  c.values(values);
  c.text(text);
  c.issuer(issuer_);
  commands_.publish(c);
}

std::optional<kinematics::JointVector> CellClient::joints() {
  std::lock_guard lock(mutex_);
  if (!have_q_) return std::nullopt;
  return q_;
}

std::optional<msg::RobotMode> CellClient::mode() {
  std::lock_guard lock(mutex_);
  if (!status_msg_) return std::nullopt;
  return status_msg_->mode();
}

std::string CellClient::stop_reason() {
  std::lock_guard lock(mutex_);
  return status_msg_ ? status_msg_->stop_reason().to_string() : "";
}

double CellClient::stat(const std::string& key, double fallback) {
  std::lock_guard lock(mutex_);
  auto it = stats_.find(key);
  return it == stats_.end() ? fallback : it->second;
}

std::string CellClient::message(const std::string& component) {
  std::lock_guard lock(mutex_);
  auto it = messages_.find(component);
  return it == messages_.end() ? "" : it->second;
}

bool wait_until(const std::string& what, double timeout_s, const std::function<bool()>& done) {
  spdlog::debug("waiting: {}", what);
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::nanoseconds>(
                         std::chrono::duration<double>(timeout_s));
  while (std::chrono::steady_clock::now() < until) {
    if (done()) return true;
    if (runtime::StopSignal::wait_for(std::chrono::milliseconds(20))) return false;
  }
  spdlog::error("timeout after {} s: {}", timeout_s, what);
  return false;
}

}  // namespace vigor::operator_tool
