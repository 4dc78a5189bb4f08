#include "vigor/launch/launcher.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/orphaned_segments.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"

namespace vigor::launch {

using vigor::runtime::ChildProcess;
using vigor::runtime::ExitStatus;
using vigor::runtime::StopSignal;

namespace {

std::mutex g_output_mutex;

std::string resolve_command(const std::string& command, const std::string& bin_dir) {
  if (command.find('/') != std::string::npos) return command;
  const auto local = std::filesystem::path(bin_dir) / command;
  if (std::filesystem::exists(local)) return local.string();
  return command;  // execvpe looks it up in PATH
}

struct Running {
  const ProcessEntry* entry = nullptr;
  std::unique_ptr<ChildProcess> child;
  int restarts = 0;
};

class Launch {
 public:
  Launch(const LaunchFile& file, const LaunchOptions& options) : file_(file), options_(options) {
    if (options.summary) {
      // Not registered: the default logger is also called "launch".
      progress_ = std::make_shared<spdlog::logger>(
          "launch", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
      progress_->set_pattern(runtime::kLogPattern);
    }
    if (!options.log_dir.empty()) std::filesystem::create_directories(options.log_dir);
    domain_ = options.domain_id >= 0 ? options.domain_id
                                     : file.domain_id.value_or(runtime::resolve_domain_id(-1));
    participant_ = std::make_unique<runtime::Participant>(
        runtime::ParticipantOptions{"vigor_launch", domain_, options.dds_profiles,
                                    "vigor_participant"});
    health_ = std::make_unique<runtime::Subscriber<msg::Health>>(
        *participant_, "health", runtime::QosKind::kLatched,
        [this](const msg::Health& h, const runtime::SampleMeta&) {
          std::lock_guard lock(mutex_);
          alive_.insert(h.name().to_string());
          beats_[h.name().to_string()] = {h.pid(), h.header().stamp_ns()};
        });
  }

  int run() {
    spdlog::info("launch '{}': {} processes on DDS domain {}", file_.name, file_.processes.size(),
                 domain_);
    step("launch '" + file_.name + "': " + std::to_string(file_.processes.size()) +
         " processes on DDS domain " + std::to_string(domain_) +
         (options_.log_dir.empty() ? "" : ", a log per process in " + options_.log_dir));
    if (!take_over()) return 1;
    clean_orphaned_segments("before the start");
    running_.reserve(file_.processes.size());
    for (const auto& entry : file_.processes) {
      if (StopSignal::requested()) return stop_all("stop requested while starting", 0);
      if (entry.start_delay_s > 0 &&
          StopSignal::wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(
              std::chrono::duration<double>(entry.start_delay_s)))) {
        return stop_all("stop requested while starting", 0);
      }
      auto& r = running_.emplace_back();
      r.entry = &entry;
      if (!start(r)) {
        if (entry.required) return stop_all("'" + entry.name + "' could not start", 1);
        spdlog::warn("optional process '{}' could not start; going on without it", entry.name);
        r.child.reset();
        continue;
      }
      if (!wait_ready(r)) {
        if (StopSignal::requested()) return stop_all("stop requested while starting", 0);
        if (auto s = r.child->poll()) {
          if (auto code = on_exit(r, *s)) return *code;
          continue;
        }
        return stop_all("'" + entry.name + "' never became ready" + log_hint(entry.name), 1);
      }
      step("'" + entry.name + (entry.ready == Readiness::kStarted ? "' started" : "' ready"));
    }
    spdlog::info("launch '{}': all processes ready", file_.name);
    return supervise();
  }

 private:
  // A cell on this domain whose components still beat is another launch's (or one whose launcher
  // was killed: its children stop on their own, stop_with_parent). Waits for them to end, up to
  // takeover_wait_s, or says which ones still run and refuses: two robot gateways would drive
  // one arm.
  bool take_over() {
    using Clock = std::chrono::steady_clock;
    const auto listen_until = Clock::now() + std::chrono::milliseconds(1500);
    const auto give_up = listen_until + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(options_.takeover_wait_s));
    bool waited = false;
    for (;;) {
      const std::vector<std::string> others = still_beating();
      if (others.empty() && Clock::now() >= listen_until) {
        if (waited) step("the previous launch's processes have ended: taking over");
        return true;
      }
      if (!others.empty() && !waited) {
        waited = true;
        spdlog::warn("processes of this cell already run on DDS domain {}: {}; waiting up to {} s "
                     "for them to end",
                     domain_, join(others), options_.takeover_wait_s);
      }
      if (!others.empty() && Clock::now() >= give_up) {
        spdlog::error("not starting: processes of this cell still run on DDS domain {} after {} s: "
                      "{}. Another launch runs this cell: stop it (its launcher, or these pids), "
                      "or give this launch another --domain",
                      domain_, options_.takeover_wait_s, join(others));
        step("not started: another launch of this cell runs on DDS domain " +
             std::to_string(domain_));
        return false;
      }
      if (StopSignal::wait_for(std::chrono::milliseconds(100))) return false;
    }
  }
  // The file's processes heard with a heartbeat stamped in the last 3 s (a latched sample of a
  // process killed a while ago is older: its participant lingers in discovery, it does not beat).
  std::vector<std::string> still_beating() {
    const int64_t now = runtime::now_ns();
    std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (const auto& e : file_.processes) {
      const auto it = beats_.find(e.name);
      if (it == beats_.end() || now - it->second.stamp_ns > 3'000'000'000LL) continue;
      out.push_back("'" + e.name + "' (pid " + std::to_string(it->second.pid) + ")");
    }
    return out;
  }
  static std::string join(const std::vector<std::string>& items) {
    std::string out;
    for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
    return out;
  }

  bool start(Running& r) {
    const auto& e = *r.entry;
    runtime::ProcessSpec spec;
    spec.argv.push_back(resolve_command(e.command, options_.bin_dir));
    spec.argv.insert(spec.argv.end(), e.args.begin(), e.args.end());
    if (e.pass_name) {
      spec.argv.push_back("--name");
      spec.argv.push_back(e.name);
    }
    spec.env = file_.env;
    spec.realtime_priority = e.realtime_priority;
    spec.stop_with_parent = true;  // started from this (the main) thread only
    for (const auto& [k, v] : e.env) spec.env[k] = v;
    spec.env["VIGOR_DOMAIN_ID"] = std::to_string(domain_);
    if (!options_.dds_profiles.empty()) spec.env["VIGOR_DDS_PROFILES"] = options_.dds_profiles;
    const std::string prefix = "[" + e.name + "] ";
    const bool shown = options_.shown.empty() || options_.shown.count(e.name) > 0;
    std::shared_ptr<std::ofstream> log;
    if (!options_.log_dir.empty()) {
      log = std::make_shared<std::ofstream>(log_path(e.name), std::ios::app);
      if (!*log) spdlog::warn("cannot write {}: '{}' is not logged", log_path(e.name), e.name);
    }
    spec.on_line = [prefix, shown, log](const std::string& line) {
      if (log) *log << line << std::endl;  // each on its own reader thread: no lock needed
      if (!shown) return;
      std::lock_guard lock(g_output_mutex);
      std::cout << prefix << line << std::endl;
    };
    {
      std::lock_guard lock(mutex_);
      alive_.erase(e.name);
    }
    try {
      r.child = std::make_unique<ChildProcess>(std::move(spec));
    } catch (const std::exception& ex) {
      spdlog::error("{}", ex.what());
      return false;
    }
    spdlog::info("started '{}' (pid {})", e.name, r.child->pid());
    return true;
  }

  bool wait_ready(Running& r) {
    const auto& e = *r.entry;
    if (e.ready == Readiness::kStarted) return true;
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(e.ready_timeout_s));
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard lock(mutex_);
        if (alive_.count(e.name)) {
          spdlog::info("'{}' is ready (first heartbeat)", e.name);
          return true;
        }
      }
      if (r.child->poll()) return false;
      if (StopSignal::wait_for(std::chrono::milliseconds(20))) return false;
    }
    spdlog::error("'{}' sent no heartbeat within {} s", e.name, e.ready_timeout_s);
    return false;
  }

  int supervise() {
    while (!StopSignal::wait_for(std::chrono::milliseconds(50))) {
      for (auto& r : running_) {
        if (!r.child) continue;
        if (const auto status = r.child->poll()) {
          if (auto code = on_exit(r, *status)) return *code;
        }
      }
    }
    return stop_all("stop requested (signal " + std::to_string(StopSignal::signal_number()) + ")",
                    0);
  }

  // What a process's end means for the launch: its exit code if the launch is over.
  std::optional<int> on_exit(Running& r, const ExitStatus& status) {
    const auto& e = *r.entry;
    if (e.completes_launch) {
      spdlog::info("'{}' completed: {}", e.name, status.describe());
      step("'" + e.name + "' completed: " + status.describe());
      return stop_all("'" + e.name + "' completed", status.success() ? 0 : 1);
    }
    const bool restart = (e.restart == RestartPolicy::kAlways ||
                          (e.restart == RestartPolicy::kOnFailure && !status.success())) &&
                         r.restarts < max_restarts(e);
    // A process killed by a signal leaves its data-sharing segments (a 30 MB file per camera writer).
    if (!status.exited) clean_orphaned_segments("after '" + e.name + "' was killed");
    if (restart) {
      ++r.restarts;
      spdlog::warn("'{}' ended ({}); restart {} of {}", e.name, status.describe(), r.restarts,
                   max_restarts(e));
      if (start(r) && wait_ready(r)) return std::nullopt;
      if (auto s = r.child ? r.child->poll() : std::nullopt) return on_exit(r, *s);
      if (e.required) {
        return stop_all("'" + e.name + "' could not be restarted" + log_hint(e.name), 1);
      }
      r.child.reset();
      return std::nullopt;
    }
    if (e.required) {
      spdlog::error("required process '{}' ended: {}{}", e.name, status.describe(),
                    log_hint(e.name));
      return stop_all("required process '" + e.name + "' ended", 1);
    }
    spdlog::warn("optional process '{}' ended: {}{}", e.name, status.describe(), log_hint(e.name));
    r.child.reset();
    return std::nullopt;
  }

  // Stops in reverse start order; a process that does not stop cleanly makes the result 1.
  int stop_all(const std::string& why, int code) {
    spdlog::info("stopping all processes: {}", why);
    for (auto it = running_.rbegin(); it != running_.rend(); ++it) {
      if (!it->child) continue;
      const bool was_running = !it->child->poll().has_value();
      const ExitStatus s = it->child->stop();
      if (was_running) {
        if (s.success()) {
          spdlog::info("'{}' stopped cleanly", it->entry->name);
        } else {
          spdlog::warn("'{}' did not stop cleanly: {}{}", it->entry->name, s.describe(),
                       log_hint(it->entry->name));
          if (code == 0) code = 1;
        }
      }
    }
    step(code == 0 ? "stopped: every process ended cleanly"
                   : "stopped: exit code " + std::to_string(code));
    return code;
  }

  void clean_orphaned_segments(const std::string& when) {
    const auto removed = runtime::remove_orphaned_segments();
    if (removed.files > 0) {
      spdlog::info("removed {} data-sharing segments no process uses ({:.1f} MB) {}", removed.files,
                   static_cast<double>(removed.bytes) / 1e6, when);
    }
  }

  int max_restarts(const ProcessEntry& e) const {
    return options_.max_restarts >= 0 ? options_.max_restarts : e.max_restarts;
  }

  // One line of the launch's progress, when a summary was asked for.
  void step(const std::string& text) {
    if (progress_) progress_->info("{}", text);
  }
  std::string log_path(const std::string& name) const {
    return (std::filesystem::path(options_.log_dir) / (name + ".log")).string();
  }
  // Where to read what a process said, for the messages about its end.
  std::string log_hint(const std::string& name) const {
    return options_.log_dir.empty() ? "" : " (its log: " + log_path(name) + ")";
  }

  const LaunchFile& file_;
  const LaunchOptions& options_;
  std::shared_ptr<spdlog::logger> progress_;
  int domain_ = 0;
  std::unique_ptr<runtime::Participant> participant_;
  std::unique_ptr<runtime::Subscriber<msg::Health>> health_;
  std::mutex mutex_;
  std::set<std::string> alive_;
  struct Beat {
    uint32_t pid = 0;
    int64_t stamp_ns = 0;
  };
  std::map<std::string, Beat> beats_;  // the latest heartbeat of each name
  std::vector<Running> running_;
};

}  // namespace

int run_launch(const LaunchFile& file, const LaunchOptions& options) {
  Launch launch(file, options);
  return launch.run();
}

}  // namespace vigor::launch
