// crash_recovery (issue 12): the eye-in-hand cell under `vigor launch`
// (deploy/cell-eye-in-hand.yaml, every process `restart: on-failure`), each component in turn
// SIGKILLed at a random moment every min..max_interval_s, `--runs` times, restarted by the
// launcher and by nothing else (no /dev/shm cleaning, no waiting for leases). Then the launcher
// itself, SIGKILLed and started again while its children live.
//
// A component has recovered when the new process heard every one of its inputs within 2 s of
// its restart (the launcher's "started" line): its heartbeat's rx_first.INPUT stamps
// (runtime::InputLog). robot_sim has no heartbeat: it has recovered when the gateway publishes
// joint states of the new controller's cycles (its cycle index starts again), which the gateway
// sends only after answering them. The launcher has recovered when every child of the killed one
// stopped cleanly (exit 0: they get SIGTERM when it dies) and the new launch's pose_servo hears
// tracker/pose again, i.e. the whole chain runs.
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <regex>
#include <thread>

#include "experiment_environment.hpp"
#include "experiment_registry.hpp"
#include "scenes.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/test_env.hpp"
#include "vigor_msgs/Health.h"
#include "vigor_msgs/JointState.h"

namespace vigor::experiments {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr double kRecoveredWithinS = 2.0;
constexpr auto kGiveUp = 20s;  // a component not back by then counts this long, not recovered

struct Component {
  std::string name;
  std::vector<std::string> inputs;  // the topics (or sockets) it must hear; robot_sim: none
};
// Launch order, which is also the order they are killed in.
const std::vector<Component> kComponents = {
    {"robot_sim", {}},
    {"robot_gateway", {"controller_link", "robot/cmd_screw"}},
    {"sim_camera", {"robot/joint_state"}},
    {"edge_tracker", {"camera/eye/frame"}},
    {"pose_servo", {"tracker/pose"}},
};

struct Started {
  pid_t pid = 0;
  int64_t wall_ns = 0;  // when the launcher said so
};

// The cell under one launcher at a time; what it says and what the cell publishes.
class LaunchedCell {
 public:
  LaunchedCell(std::string run_dir, int domain)
      : run_dir_(std::move(run_dir)),
        domain_(domain),
        participant_({"crash_recovery", domain_, "", "vigor_participant"}),
        health_(participant_, "health", runtime::QosKind::kLatched,
                [this](const msg::Health& h, const runtime::SampleMeta&) {
                  std::lock_guard lock(mutex_);
                  const auto pid = static_cast<pid_t>(h.pid());
                  health_by_pid_[pid] = h;
                  first_beat_ns_.try_emplace(pid, runtime::now_ns());
                }),
        joints_(participant_, "robot/joint_state", runtime::QosKind::kState,
                [this](const msg::JointState& j, const runtime::SampleMeta&) {
                  std::lock_guard lock(mutex_);
                  if (j.cycle_index() < last_cycle_index_)
                    controller_restart_ns_ = runtime::now_ns();
                  last_cycle_index_ = j.cycle_index();
                }) {
    // Orphans (the children of a killed launcher) become ours, so that their exit status can
    // be read: a clean stop is exit 0.
    prctl(PR_SET_CHILD_SUBREAPER, 1);
    start_launcher();
  }
  ~LaunchedCell() { stop(); }
  // Stops the launch (SIGTERM); whether the launcher said every process stopped cleanly.
  bool stop() {
    if (!launcher_) return true;
    const auto status = launcher_->stop(30s);
    launcher_.reset();
    if (!status.success()) {
      spdlog::warn("the last launch ended {} (logs kept in {}/logs)", status.describe(), run_dir_);
    }
    return status.success();
  }

  void start_launcher() {
    runtime::ProcessSpec spec;
    spec.argv = {std::getenv("VIGOR_BIN_DIR") + std::string("/vigor"),
                 "launch",
                 source_path("deploy/cell-eye-in-hand.yaml"),
                 "--domain",
                 std::to_string(domain_),
                 "--max-restarts",
                 "100000",
                 "--log-dir",
                 run_dir_ + "/logs"};
    spec.env = {{"VIGOR_RUN_DIR", run_dir_},
                {"VIGOR_CONTROLLER_PORT", std::to_string(31000 + domain_)}};
    spec.on_line = [this](const std::string& line) { on_launcher_line(line); };
    launcher_ = std::make_unique<runtime::ChildProcess>(std::move(spec));
  }
  pid_t launcher_pid() const { return launcher_->pid(); }
  void kill_launcher() {
    launcher_->send_signal(SIGKILL);
    launcher_->wait_for(5s);
  }

  std::optional<Started> started(const std::string& name) {
    std::lock_guard lock(mutex_);
    const auto it = started_.find(name);
    if (it == started_.end()) return std::nullopt;
    return it->second;
  }
  // When `pid` had heard every input (the latest of their first samples), if it has.
  std::optional<int64_t> inputs_heard_ns(pid_t pid, const std::vector<std::string>& inputs) {
    std::lock_guard lock(mutex_);
    const auto it = health_by_pid_.find(pid);
    if (it == health_by_pid_.end()) return std::nullopt;
    int64_t latest = 0;
    for (const auto& input : inputs) {
      double first_s = 0;
      for (const auto& kv : it->second.stats()) {
        if (kv.key() == "rx_first." + input) first_s = kv.value();
      }
      if (first_s <= 0) return std::nullopt;
      latest = std::max(latest, static_cast<int64_t>(first_s * 1e9));
    }
    return latest;
  }
  std::optional<int64_t> first_beat_ns(pid_t pid) {
    std::lock_guard lock(mutex_);
    const auto it = first_beat_ns_.find(pid);
    if (it == first_beat_ns_.end()) return std::nullopt;
    return it->second;
  }
  std::optional<int64_t> controller_restart_after(int64_t wall_ns) {
    std::lock_guard lock(mutex_);
    if (controller_restart_ns_ < wall_ns) return std::nullopt;
    return controller_restart_ns_;
  }
  // The cell runs: every component heard its inputs, robot_sim's cycles reach DDS.
  bool running() {
    for (const auto& c : kComponents) {
      if (c.inputs.empty()) continue;
      const auto s = started(c.name);
      if (!s || !inputs_heard_ns(s->pid, c.inputs)) return false;
    }
    return true;
  }

 private:
  void on_launcher_line(const std::string& line) {
    static const std::regex kStarted("started '([^']+)' \\(pid ([0-9]+)\\)");
    std::smatch m;
    if (!std::regex_search(line, m, kStarted)) return;
    std::lock_guard lock(mutex_);
    started_[m[1]] = {static_cast<pid_t>(std::stol(m[2])), runtime::now_ns()};
  }

  std::string run_dir_;
  int domain_;
  runtime::Participant participant_;
  std::mutex mutex_;
  std::map<std::string, Started> started_;
  std::map<pid_t, msg::Health> health_by_pid_;
  std::map<pid_t, int64_t> first_beat_ns_;  // when this program heard each process first
  uint64_t last_cycle_index_ = 0;
  int64_t controller_restart_ns_ = 0;
  runtime::Subscriber<msg::Health> health_;
  runtime::Subscriber<msg::JointState> joints_;
  std::unique_ptr<runtime::ChildProcess> launcher_;
};

// What the data-sharing segments in /dev/shm hold now (a killed writer's stay until the
// launcher removes them).
double datasharing_mb() {
  uint64_t bytes = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/dev/shm", ec)) {
    if (e.path().filename().string().rfind("fast_datasharing_", 0) != 0) continue;
    std::error_code size_ec;
    const auto size = std::filesystem::file_size(e.path(), size_ec);
    if (!size_ec) bytes += size;
  }
  return static_cast<double>(bytes) / 1e6;
}

struct Tally {
  int cycles = 0, recovered = 0;
  std::vector<double> recovery_s, since_kill_s;
  json line(const std::string& component) const {
    std::vector<double> sorted = recovery_s;
    std::sort(sorted.begin(), sorted.end());
    return {
        {"component", component},
        {"cycles", cycles},
        {"recovered", recovered},
        {"max_recovery_s", sorted.empty() ? 0.0 : sorted.back()},
        {"median_recovery_s", sorted.empty() ? 0.0 : sorted[sorted.size() / 2]},
        {"max_since_kill_s",
         since_kill_s.empty() ? 0.0 : *std::max_element(since_kill_s.begin(), since_kill_s.end())}};
  }
};

// One SIGKILL of `c` and its recovery, into `tally`.
void kill_and_watch(LaunchedCell& cell, const Component& c, Tally& tally) {
  const auto before = cell.started(c.name);
  if (!before) throw std::runtime_error("the launcher never said it started " + c.name);
  const int64_t kill_ns = runtime::now_ns();
  ::kill(before->pid, SIGKILL);
  ++tally.cycles;
  std::optional<Started> after;
  std::optional<int64_t> heard_ns;
  test::eventually(
      [&] {
        after = cell.started(c.name);
        if (!after || after->pid == before->pid) return false;
        heard_ns = c.inputs.empty() ? cell.controller_restart_after(after->wall_ns)
                                    : cell.inputs_heard_ns(after->pid, c.inputs);
        return heard_ns.has_value();
      },
      kGiveUp);
  const double give_up_s = std::chrono::duration<double>(kGiveUp).count();
  const double recovery = heard_ns ? (*heard_ns - after->wall_ns) * 1e-9 : give_up_s;
  const double since_kill = heard_ns ? (*heard_ns - kill_ns) * 1e-9 : give_up_s;
  tally.recovery_s.push_back(recovery);
  tally.since_kill_s.push_back(since_kill);
  if (heard_ns && recovery <= kRecoveredWithinS) {
    ++tally.recovered;
  } else {
    spdlog::warn("{} cycle {}: {}", c.name, tally.cycles,
                 heard_ns ? fmt::format("inputs heard only {:.2f} s after the restart", recovery)
                 : after && after->pid != before->pid
                     ? fmt::format("restarted (pid {}) but did not hear its inputs in {} s",
                                   after->pid, give_up_s)
                     : fmt::format("not restarted in {} s", give_up_s));
  }
  const auto beat = after ? cell.first_beat_ns(after->pid) : std::nullopt;
  spdlog::info(
      "{} cycle {}: recovery {:.3f} s ({:.3f} s after the kill; first heartbeat {:.3f} s "
      "after the restart)",
      c.name, tally.cycles, recovery, since_kill, beat ? (*beat - after->wall_ns) * 1e-9 : -1.0);
}

// The launcher SIGKILLed with its children running, a new one started at once.
void kill_launcher_and_watch(LaunchedCell& cell, Tally& tally, int& stopped_cleanly,
                             std::vector<std::string>& unclean) {
  std::vector<std::pair<std::string, pid_t>> children;
  for (const auto& c : kComponents) {
    if (const auto s = cell.started(c.name)) children.emplace_back(c.name, s->pid);
  }
  const int64_t kill_ns = runtime::now_ns();
  cell.kill_launcher();
  ++tally.cycles;
  cell.start_launcher();
  bool clean = true;
  for (const auto& [name, pid] : children) {
    int status = 0;
    const auto until = Clock::now() + 15s;
    pid_t r = 0;
    while ((r = ::waitpid(pid, &status, WNOHANG)) == 0 && Clock::now() < until) {
      std::this_thread::sleep_for(10ms);
    }
    if (r != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      clean = false;
      const std::string how = r != pid            ? "still running after 15 s"
                              : WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                                  : "signal " + std::to_string(WTERMSIG(status));
      unclean.push_back(name + ": " + how);
      if (r != pid) ::kill(pid, SIGKILL);
    }
  }
  if (clean) ++stopped_cleanly;
  const auto pose_servo = kComponents.back();
  std::optional<int64_t> heard_ns;
  test::eventually(
      [&] {
        const auto s = cell.started(pose_servo.name);
        if (!s || s->wall_ns < kill_ns) return false;
        heard_ns = cell.inputs_heard_ns(s->pid, pose_servo.inputs);
        return heard_ns.has_value();
      },
      60s);
  const double recovery = heard_ns ? (*heard_ns - kill_ns) * 1e-9 : 60.0;
  tally.recovery_s.push_back(recovery);
  tally.since_kill_s.push_back(recovery);
  if (heard_ns && clean) ++tally.recovered;
  spdlog::info("launcher cycle {}: children stopped {}, cell back {:.2f} s after the kill",
               tally.cycles, clean ? "cleanly" : "NOT cleanly", recovery);
  // The next kill finds a whole cell.
  test::eventually([&] { return cell.running(); }, 30s);
}

json crash_recovery(const ExperimentOptions& options) {
  default_process_environment();
  const int cycles = options.runs > 0 ? options.runs : 100;
  const int only = static_cast<int>(options.parameter("only"));
  const int launcher_cycles = static_cast<int>(options.parameter("launcher_cycles"));
  const double min_s = options.parameter("min_interval_s");
  const double max_s = std::max(min_s, options.parameter("max_interval_s"));
  if (only < 0 || only > static_cast<int>(kComponents.size())) {
    throw std::invalid_argument("only: expected 0 (all) or 1.." +
                                std::to_string(kComponents.size()));
  }
  const auto run_dir = std::filesystem::temp_directory_path() /
                       ("vigor-crash-recovery-" + std::to_string(::getpid()));
  std::filesystem::create_directories(run_dir);
  const int domain = std::atoi(std::getenv("VIGOR_DOMAIN_ID"));
  spdlog::info("crash_recovery: cell on domain {}, logs in {}/logs", domain, run_dir.string());

  const double datasharing_mb_before = datasharing_mb();
  std::mt19937 random(options.seed);
  std::uniform_real_distribution<double> interval(min_s, max_s);
  json lines = json::array();
  bool launch_stopped_cleanly = false;
  {
    LaunchedCell cell(run_dir.string(), domain);
    if (!test::eventually([&] { return cell.running(); }, 90s)) {
      throw std::runtime_error("the cell did not come up in 90 s (logs in " + run_dir.string() +
                               "/logs)");
    }
    for (size_t i = 0; i < kComponents.size(); ++i) {
      if (only != 0 && static_cast<int>(i) + 1 != only) continue;
      Tally tally;
      auto next_kill = Clock::now();
      for (int k = 0; k < cycles; ++k) {
        next_kill += std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(interval(random)));
        std::this_thread::sleep_until(std::max(next_kill, Clock::now()));
        kill_and_watch(cell, kComponents[i], tally);
        // The next victim must find a whole cell (a restarted gateway, say, needs the others).
        test::eventually([&] { return cell.running(); }, 30s);
      }
      json line = tally.line(kComponents[i].name);
      line["datasharing_mb_after"] = datasharing_mb();
      lines.push_back(line);
    }
    if (launcher_cycles > 0 && only == 0) {
      Tally tally;
      int stopped_cleanly = 0;
      std::vector<std::string> unclean;
      for (int k = 0; k < launcher_cycles; ++k) {
        std::this_thread::sleep_for(std::chrono::duration<double>(interval(random)));
        kill_launcher_and_watch(cell, tally, stopped_cleanly, unclean);
      }
      json line = tally.line("launcher");
      line["datasharing_mb_after"] = datasharing_mb();
      line["children_stopped_cleanly"] = stopped_cleanly;
      line["unclean_stops"] = unclean;
      lines.push_back(line);
    }
    launch_stopped_cleanly = cell.stop();
  }
  bool all_recovered = launch_stopped_cleanly;
  for (const auto& line : lines)
    all_recovered = all_recovered && line["recovered"] == line["cycles"];
  if (all_recovered) {
    std::error_code ignored;
    std::filesystem::remove_all(run_dir, ignored);
  } else {
    spdlog::warn("logs of every process kept in {}/logs", run_dir.string());
  }
  for (auto& line : lines) {
    line["experiment"] = "crash_recovery";
    line["recovered_within_s"] = kRecoveredWithinS;
    line["datasharing_mb_before"] = datasharing_mb_before;
    line["parameters"] = options.parameters_json();
  }
  return lines;
}

const Registration registration{
    "crash_recovery",
    {"each component of the launched cell SIGKILLed --runs times (default 100), then the "
     "launcher; recovered: its inputs heard within 2 s of the restart (processes)",
     crash_recovery,
     {{"min_interval_s", {3, "shortest time between two kills"}},
      {"max_interval_s", {6, "longest time between two kills"}},
      {"only",
       {0,
        "0: every component; 1-5: only robot_sim, robot_gateway, sim_camera, "
        "edge_tracker or pose_servo (no launcher cycles)"}},
      {"launcher_cycles", {20, "times the launcher itself is killed and started again"}}}}};

}  // namespace
}  // namespace vigor::experiments
