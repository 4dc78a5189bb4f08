// control_jitter (issue 12): how long the gateway takes to answer the controller's 4 ms cycles,
// with the machine idle and loaded. robot_sim and robot_gateway run as processes with the
// cell's scheduling (deploy/cell-eye-in-hand.yaml: robot_sim and the gateway's controller-link
// thread SCHED_FIFO 50); the gateway is armed and fed zero screws at 25 Hz, as the servo does.
// The latency is the gateway's own measure (AnswerLatency: the cycle's start on robot_sim's clock
// to the Command leaving, read from its heartbeat); missed cycles are robot_sim's count of States
// not answered before its next cycle, the cycles its watchdog judges.
//   loaded: two threads streaming through 256 MiB each and one writing and fsyncing a file, at
//   normal priority, the shape of a `make -j2` beside the cell.
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <regex>
#include <thread>
#include <vector>

#include "experiment_environment.hpp"
#include "experiment_registry.hpp"
#include "vigor/test/robot_cell.hpp"

namespace vigor::experiments {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

// Normal-priority work that competes for the cores, the caches and the disk.
class Load {
 public:
  Load(int memory_threads, bool disk) {
    for (int i = 0; i < memory_threads; ++i) {
      threads_.emplace_back([this] {
        std::vector<uint64_t> buffer(256u << 20 >> 3, 1);
        uint64_t sum = 0;
        while (!stop_) {
          for (size_t j = 0; j < buffer.size() && !stop_; j += 8) sum += buffer[j]++;
        }
        sink_ += sum;
      });
    }
    if (!disk) return;
    threads_.emplace_back([this] {
      const auto path = std::filesystem::temp_directory_path() /
                        ("vigor-jitter-load-" + std::to_string(::getpid()));
      std::vector<char> block(1 << 20, 'x');
      while (!stop_) {
        const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (fd < 0) break;
        for (int k = 0; k < 16 && !stop_; ++k) {
          if (::write(fd, block.data(), block.size()) < 0) break;
        }
        ::fsync(fd);
        ::close(fd);
      }
      std::error_code ignored;
      std::filesystem::remove(path, ignored);
    });
  }
  ~Load() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> sink_{0};
  std::vector<std::thread> threads_;
};

json run_case(const std::string& name, double duration_s, int realtime_priority, int memory_threads,
              bool disk) {
  test::RobotCell cell({{}, {"controller.state_timeout_ms=100"}, "", false, realtime_priority});
  cell.arm();
  test::Repeating servo(40ms, [&] { cell.publish_screw({0, 0, 0, 0, 0, 0}); });
  std::unique_ptr<Load> load;
  if (name == "loaded") load = std::make_unique<Load>(memory_threads, disk);
  spdlog::info("control_jitter {}: {} s", name, duration_s);
  std::this_thread::sleep_for(std::chrono::duration<double>(duration_s));
  load.reset();
  // The heartbeat after the run carries the whole run's figures.
  const auto answers_then = cell.health_stat("robot_gateway", "answers").value_or(0);
  test::eventually(
      [&] { return cell.health_stat("robot_gateway", "answers").value_or(0) > answers_then; }, 3s);
  auto stat = [&](const std::string& key) {
    const auto v = cell.health_stat("robot_gateway", key);
    if (!v) throw std::runtime_error("the gateway's heartbeat has no " + key + "\n" + cell.logs());
    return *v;
  };
  const json line = {{"experiment", "control_jitter"},
                     {"case", name},
                     {"answers", stat("answers")},
                     {"p50_ms", stat("answer_p50_ms")},
                     {"p99_ms", stat("answer_p99_ms")},
                     {"max_ms", stat("answer_max_ms")},
                     {"mode_at_end", static_cast<int>(cell.mode())},
                     {"stop_reason", cell.stop_reason()}};
  servo.stop();
  const std::string said = cell.stop_controller();
  static const std::regex kStopped(
      "stopped after ([0-9]+) cycles \\(([0-9]+) overruns, ([0-9]+) late commands, ([0-9]+) "
      "missed cycles\\)");
  std::smatch m;
  if (!std::regex_search(said, m, kStopped)) {
    throw std::runtime_error("robot_sim did not report its cycles\n" + said);
  }
  json out = line;
  out["cycles"] = std::stoull(m[1]);
  out["overruns"] = std::stoull(m[2]);
  out["late_commands"] = std::stoull(m[3]);
  out["missed_cycles"] = std::stoull(m[4]);
  return out;
}

json control_jitter(const ExperimentOptions& options) {
  default_process_environment();
  const double duration_s = options.parameter("duration_s");
  const int priority = static_cast<int>(options.parameter("realtime_priority"));
  const int memory_threads = static_cast<int>(options.parameter("memory_threads"));
  const bool disk = options.parameter("disk") != 0;
  const bool idle = options.parameter("idle") != 0;
  json lines = json::array();
  for (const std::string name : {"idle", "loaded"}) {
    if (name == "idle" && !idle) continue;
    json line = run_case(name, duration_s, priority, memory_threads, disk);
    line["parameters"] = options.parameters_json();
    lines.push_back(line);
  }
  return lines;
}

const Registration registration{
    "control_jitter",
    {"the gateway's answer to the controller's 4 ms cycles, idle and under a make -j2-like "
     "load (processes)",
     control_jitter,
     {{"duration_s", {60, "seconds each case runs"}},
      {"memory_threads", {2, "loaded: threads streaming through 256 MiB each"}},
      {"disk", {1, "loaded: 1: a thread writing and fsyncing 16 MiB files, 0: none"}},
      {"idle", {1, "1: run the idle case first, 0: only the loaded one"}},
      {"realtime_priority",
       {50,
        "SCHED_FIFO priority of robot_sim and the gateway's controller link thread (0: "
        "normal)"}}}}};

}  // namespace
}  // namespace vigor::experiments
