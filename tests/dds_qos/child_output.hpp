#pragma once
// A child process whose output lines are kept (ProcessSpec::on_line), and the dds_qos
// subscriber process, whose "counts" lines are parsed.
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vigor/runtime/process.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::test {

class CapturedChild {
 public:
  explicit CapturedChild(std::vector<std::string> argv)
      : state_(std::make_shared<State>()),
        process_(std::make_unique<runtime::ChildProcess>(runtime::ProcessSpec{
            std::move(argv),
            {},
            [state = state_](const std::string& line) { state->add(line); },
            {}})),
        pid_(process_->pid()) {}

  // Valid until wait_for_exit() has seen the end.
  runtime::ChildProcess& process() { return *process_; }
  pid_t pid() const { return pid_; }

  // Waits up to `timeout` for the process to end, then for its last line of output (the reader
  // thread is joined), so that lines() is complete. nullopt while it still runs.
  std::optional<runtime::ExitStatus> wait_for_exit(std::chrono::milliseconds timeout) {
    if (!process_) return status_;
    status_ = process_->wait_for(timeout);
    if (status_) process_.reset();
    return status_;
  }

  std::vector<std::string> lines() const {
    std::lock_guard lock(state_->mutex);
    return state_->lines;
  }
  bool printed(const std::string& needle) const {
    for (const auto& l : lines()) {
      if (l.find(needle) != std::string::npos) return true;
    }
    return false;
  }

 protected:
  struct State {
    mutable std::mutex mutex;
    std::vector<std::string> lines;
    std::vector<int64_t> arrival_ns;  // monotonic
    void add(const std::string& line) {
      std::lock_guard lock(mutex);
      lines.push_back(line);
      arrival_ns.push_back(runtime::monotonic_ns());
    }
  };
  std::shared_ptr<State> state_;

 private:
  std::unique_ptr<runtime::ChildProcess> process_;
  pid_t pid_;
  std::optional<runtime::ExitStatus> status_;
};

// Samples the subscriber process has received per topic, as of one of its "counts" lines.
struct ReceivedCounts {
  unsigned long long command = 0, state = 0, frame = 0, image = 0;
  int64_t arrival_ns = -1;  // when we read the line; -1: no line yet
};

class QosSubscriberProcess : public CapturedChild {
 public:
  QosSubscriberProcess()
      : CapturedChild({bin("vigor_test_qos_subscriber"), "--domain", std::to_string(domain_id())}) {}

  bool wait_ready(std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    return eventually([&] { return printed("ready"); }, timeout);
  }
  // The last counts line the process printed.
  ReceivedCounts latest() const { return latest_after(-1); }
  // The last counts line that arrived after `monotonic_ns`, if any.
  ReceivedCounts latest_after(int64_t monotonic_ns) const {
    std::lock_guard lock(state_->mutex);
    for (size_t i = state_->lines.size(); i-- > 0;) {
      if (state_->arrival_ns[i] <= monotonic_ns) break;
      ReceivedCounts c;
      if (std::sscanf(state_->lines[i].c_str(),
                      "counts command=%llu state=%llu frame=%llu image=%llu", &c.command,
                      &c.state, &c.frame, &c.image) == 4) {
        c.arrival_ns = state_->arrival_ns[i];
        return c;
      }
    }
    return {};
  }
};

}  // namespace vigor::test
