#pragma once
// A vigor_cell_probe running on one host of a two-host test: the events it prints, parsed and
// kept, and the operator commands it sends. Times are the shared monotonic clock (ns).
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "vigor/runtime/process.hpp"

namespace vigor::test {

struct JointSample {
  int64_t t = 0, stamp = 0;
  uint64_t cycle = 0;
  double speed = 0, commanded = 0;  // |qdot| measured and commanded, rad/s
  std::vector<double> q;            // rad, the arm's six joints and the turntable
};
struct ScrewSample {
  int64_t t = 0, echo = 0;
  uint64_t seq = 0;
  double speed = 0;
};

class HostProbe {
 public:
  // `on_host`: the command prefix that runs a program on the host (TwoHostNetwork::on_*).
  HostProbe(const std::function<std::vector<std::string>(std::vector<std::string>)>& on_host,
            const std::string& probe_binary, int domain, const std::string& profiles,
            const std::map<std::string, std::string>& env = {});
  ~HostProbe();

  void send(const std::string& command);        // a line of vigor_cell_probe's stdin
  int64_t sent_at(const std::string& command);  // sends, and waits until the probe wrote it

  // The events of one kind ("status", "op", "health", "sent") at or after `since`.
  std::vector<nlohmann::json> events(const std::string& kind, int64_t since = 0) const;
  std::vector<JointSample> joints(int64_t since = 0) const;
  std::optional<JointSample> last_joints() const;
  std::vector<ScrewSample> screws(int64_t since = 0) const;
  std::optional<nlohmann::json> last(const std::string& kind) const;
  // The latest health statistic `key` of `component`, `fallback` before one came.
  double stat(const std::string& component, const std::string& key, double fallback = -1) const;
  int mode() const;  // the latest robot status's mode, -1 before one came
  std::string stop_reason() const;
  // Polls `condition` every 20 ms.
  static bool wait(const std::function<bool()>& condition, std::chrono::milliseconds timeout);
  // Drops what was kept (a long experiment keeps only the current run's events).
  void forget();

 private:
  void on_line(const std::string& line);

  mutable std::mutex mutex_;
  std::vector<nlohmann::json> events_;
  std::vector<JointSample> joints_;
  std::vector<ScrewSample> screws_;
  std::optional<nlohmann::json> status_;
  std::map<std::string, nlohmann::json> health_;
  uint64_t sent_ = 0;
  std::unique_ptr<runtime::ChildProcess> process_;
};

}  // namespace vigor::test
