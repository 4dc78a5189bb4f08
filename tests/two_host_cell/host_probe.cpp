#include "host_probe.hpp"

#include <spdlog/spdlog.h>

#include <thread>

#include "vigor/runtime/time.hpp"

namespace vigor::test {

HostProbe::HostProbe(
    const std::function<std::vector<std::string>(std::vector<std::string>)>& on_host,
    const std::string& probe_binary, int domain, const std::string& profiles,
    const std::map<std::string, std::string>& env) {
  runtime::ProcessSpec spec;
  spec.env = env;
  spec.argv =
      on_host({probe_binary, "--domain", std::to_string(domain), "--dds-profiles", profiles});
  spec.on_line = [this](const std::string& line) { on_line(line); };
  spec.capture_stderr = false;
  spec.pipe_stdin = true;
  process_ = std::make_unique<runtime::ChildProcess>(std::move(spec));
}

HostProbe::~HostProbe() {
  process_->write_stdin("quit\n");
  process_->close_stdin();
  if (!process_->wait_for(std::chrono::seconds(5))) process_->stop();
}

void HostProbe::on_line(const std::string& line) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(line);
  } catch (const std::exception&) {
    spdlog::warn("cell_probe: not JSON: {}", line);
    return;
  }
  const std::string e = j.value("e", "");
  std::lock_guard lock(mutex_);
  if (e == "joints") {
    joints_.push_back(
        {j["t"], j["stamp"], j["cycle"], j["v"], j["cmd"], j["q"].get<std::vector<double>>()});
  } else if (e == "screw") {
    screws_.push_back({j["t"], j["echo"], j["seq"], j["speed"]});
  } else {
    if (e == "status") status_ = j;
    if (e == "health") health_[j.value("name", "")] = j;
    if (e == "sent") ++sent_;
    events_.push_back(std::move(j));
  }
}

void HostProbe::send(const std::string& command) {
  if (!process_->write_stdin(command + "\n")) throw std::runtime_error("cell_probe is gone");
}

int64_t HostProbe::sent_at(const std::string& command) {
  uint64_t before;
  {
    std::lock_guard lock(mutex_);
    before = sent_;
  }
  send(command);
  if (!wait(
          [&] {
            std::lock_guard lock(mutex_);
            return sent_ > before;
          },
          std::chrono::seconds(5))) {
    throw std::runtime_error("cell_probe did not send '" + command + "'");
  }
  return events("sent").back()["t"];
}

std::vector<nlohmann::json> HostProbe::events(const std::string& kind, int64_t since) const {
  std::lock_guard lock(mutex_);
  std::vector<nlohmann::json> out;
  for (const auto& j : events_) {
    if (j.value("e", "") == kind && j.value("t", int64_t{0}) >= since) out.push_back(j);
  }
  return out;
}

std::vector<JointSample> HostProbe::joints(int64_t since) const {
  std::lock_guard lock(mutex_);
  std::vector<JointSample> out;
  for (const auto& s : joints_) {
    if (s.t >= since) out.push_back(s);
  }
  return out;
}

std::optional<JointSample> HostProbe::last_joints() const {
  std::lock_guard lock(mutex_);
  if (joints_.empty()) return std::nullopt;
  return joints_.back();
}

std::vector<ScrewSample> HostProbe::screws(int64_t since) const {
  std::lock_guard lock(mutex_);
  std::vector<ScrewSample> out;
  for (const auto& s : screws_) {
    if (s.t >= since) out.push_back(s);
  }
  return out;
}

std::optional<nlohmann::json> HostProbe::last(const std::string& kind) const {
  std::lock_guard lock(mutex_);
  for (auto it = events_.rbegin(); it != events_.rend(); ++it) {
    if (it->value("e", "") == kind) return *it;
  }
  return std::nullopt;
}

double HostProbe::stat(const std::string& component, const std::string& key,
                       double fallback) const {
  std::lock_guard lock(mutex_);
  const auto it = health_.find(component);
  if (it == health_.end() || !it->second["stats"].contains(key)) return fallback;
  return it->second["stats"][key];
}

int HostProbe::mode() const {
  std::lock_guard lock(mutex_);
  return status_ ? status_->value("mode", -1) : -1;
}

std::string HostProbe::stop_reason() const {
  std::lock_guard lock(mutex_);
  return status_ ? status_->value("reason", "") : "";
}

bool HostProbe::wait(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return condition();
}

void HostProbe::forget() {
  std::lock_guard lock(mutex_);
  events_.clear();
  joints_.clear();
  screws_.clear();
}

}  // namespace vigor::test
