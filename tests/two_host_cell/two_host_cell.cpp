#include "two_host_cell.hpp"

#include <signal.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "vigor/runtime/time.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::test {

namespace {

// The direct children of `parent` (the processes a launcher started), from /proc.
std::map<std::string, std::vector<pid_t>> children_of(pid_t parent) {
  std::map<std::string, std::vector<pid_t>> out;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    // pid (comm) state ppid ...: comm may hold spaces, so parse from the last ')'.
    const auto close = line.rfind(')');
    const auto open = line.find('(');
    if (close == std::string::npos || open == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out[line.substr(open + 1, close - open - 1)].push_back(std::stoi(name));
  }
  return out;
}

}  // namespace

const char* const kFaketimeLibrary = "/usr/lib/x86_64-linux-gnu/faketime/libfaketimeMT.so.1";

const char* to_string(Host h) { return h == Host::kVision ? "vision" : "control"; }

TwoHostCell::TwoHostCell(TwoHostNetwork& net, TwoHostCellOptions options)
    : net_(net), options_(std::move(options)) {
  std::filesystem::create_directories(options_.run_dir + "/vision-state");
  vision_.profiles = source_dir() + "/deploy/dds/vision-pc.xml";
  vision_.launch_file = source_dir() + "/deploy/vision-pc.yaml";
  control_.profiles = source_dir() + "/deploy/dds/control-pc.xml";
  control_.launch_file = source_dir() + "/deploy/control-pc.yaml";
  for (const Host h : {Host::kVision, Host::kControl}) {
    side(h).probe = std::make_unique<HostProbe>(
        [this, h](std::vector<std::string> argv) { return on(h, std::move(argv)); },
        bin("vigor_cell_probe"), options_.domain, side(h).profiles, environment(h));
  }
}

TwoHostCell::~TwoHostCell() {
  for (const Host h : {Host::kVision, Host::kControl}) {
    side(h).probe.reset();
    if (side(h).launcher) stop(h);
  }
  if (discovery_server_) discovery_server_->stop();
}

std::vector<std::string> TwoHostCell::on(Host h, std::vector<std::string> argv) const {
  return h == Host::kVision ? net_.on_vision(std::move(argv)) : net_.on_control(std::move(argv));
}

std::map<std::string, std::string> TwoHostCell::environment(Host h) const {
  std::map<std::string, std::string> env = {
      {"VIGOR_DDS_PROFILES", side(h).profiles},
      {"VIGOR_DOMAIN_ID", std::to_string(options_.domain)},
      {"VIGOR_RUN_DIR", options_.run_dir + "/" + to_string(h) + "-state"}};
  // libfaketime in every process of the host (the launcher passes its environment on), not the
  // faketime wrapper, which would stand between the launcher and its pid. The wall clock only:
  // deadlines and latencies run on the monotonic clock.
  const auto offset = options_.clock_offset.find(h);
  if (offset != options_.clock_offset.end() && !offset->second.empty()) {
    env.emplace("LD_PRELOAD", kFaketimeLibrary);
    env.emplace("FAKETIME", offset->second);
    env.emplace("FAKETIME_DONT_FAKE_MONOTONIC", "1");
  }
  if (options_.discovery_server) {
    std::string server = net_.control_address();
    server += ":11811";  // (not address + ":11811": a false -Wrestrict of GCC 12)
    env["ROS_DISCOVERY_SERVER"] = server;
  }
  return env;
}

const std::string& TwoHostCell::profiles(Host h) const { return side(h).profiles; }

void TwoHostCell::start(Host h, const std::vector<std::string>& more_launch_files) {
  Side& s = side(h);
  if (s.launcher) throw std::logic_error(std::string(to_string(h)) + " already started");
  if (h == Host::kControl && options_.discovery_server && !discovery_server_) {
    runtime::ProcessSpec ds;
    // The server itself (the `fastdds discovery` wrapper forks it and leaves it behind, holding
    // our pipe, when the wrapper is killed), with the shipped profile.
    ds.argv = net_.on_control(
        {"fast-discovery-server", "-x", source_dir() + "/deploy/dds/discovery-server.xml"});
    ds.on_line = [](const std::string&) {};
    discovery_server_ = std::make_unique<runtime::ChildProcess>(std::move(ds));
  }
  std::filesystem::create_directories(options_.run_dir + "/" + to_string(h) + "-state");
  runtime::ProcessSpec spec;
  spec.argv = on(
      h, {bin("vigor"), "launch", "--domain", std::to_string(options_.domain), "--dds-profiles",
          s.profiles, "--log-dir", options_.run_dir + "/" + to_string(h) + "-logs", s.launch_file});
  spec.argv.insert(spec.argv.end(), more_launch_files.begin(), more_launch_files.end());
  spec.env = environment(h);
  spec.on_line = [this, h](const std::string& line) {
    std::lock_guard lock(lines_mutex_);
    side(h).lines.emplace_back(runtime::monotonic_ns(), line);
  };
  s.launcher = std::make_unique<runtime::ChildProcess>(std::move(spec));
}

void TwoHostCell::stop(Host h) {
  Side& s = side(h);
  if (!s.launcher) return;
  s.launcher->stop(std::chrono::seconds(15));
  s.launcher.reset();
}

void TwoHostCell::kill(Host h) {
  Side& s = side(h);
  if (!s.launcher) return;
  for (const auto& [name, pids] : children_of(s.launcher->pid())) {
    for (const pid_t pid : pids) ::kill(pid, SIGKILL);
  }
  s.launcher->send_signal(SIGKILL);
  s.launcher->wait_for(std::chrono::seconds(10));
  s.launcher.reset();
}

void TwoHostCell::kill_process(Host h, const std::string& name) {
  Side& s = side(h);
  if (!s.launcher) throw std::logic_error(std::string(to_string(h)) + " is not running");
  const auto children = children_of(s.launcher->pid());
  // /proc's comm is cut at 15 characters.
  const auto it = children.find(name.substr(0, 15));
  if (it == children.end()) {
    throw std::runtime_error(name + " is not a process of the " + to_string(h) + " PC's launcher");
  }
  for (const pid_t pid : it->second) ::kill(pid, SIGKILL);
}

std::optional<runtime::ExitStatus> TwoHostCell::wait_exit(Host h,
                                                          std::chrono::milliseconds timeout) {
  Side& s = side(h);
  if (!s.launcher) throw std::logic_error(std::string(to_string(h)) + " is not running");
  auto status = s.launcher->wait_for(timeout);
  if (status) s.launcher.reset();
  return status;
}

bool TwoHostCell::running(Host h) {
  Side& s = side(h);
  return s.launcher && !s.launcher->poll();
}

HostProbe& TwoHostCell::probe(Host h) { return *side(h).probe; }

std::string TwoHostCell::launcher_output(Host h) const {
  std::lock_guard lock(lines_mutex_);
  std::string out;
  for (const auto& [t, l] : side(h).lines) {
    out += l;
    out += '\n';
  }
  return out;
}

std::optional<int64_t> TwoHostCell::line_time(Host h, const std::string& text,
                                              int64_t since) const {
  std::lock_guard lock(lines_mutex_);
  for (const auto& [t, l] : side(h).lines) {
    if (t >= since && l.find(text) != std::string::npos) return t;
  }
  return std::nullopt;
}

}  // namespace vigor::test
