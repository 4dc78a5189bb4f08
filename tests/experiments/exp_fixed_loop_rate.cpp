// fixed_loop_rate (issue 14): the fixed-stereo loop's rate and its image -> screw latency with
// real processes: robot_sim, robot_gateway, stereo_sim (prerender: each camera rendered once and
// sent at the camera rate with fresh stamps, since rendering two 1024x768 cameras at 100 Hz would
// take more than the 2 cores), marker_tracker and ibvs_servo, a goal taught so that the law
// runs. The latency is from the exposure stamp of a pair to this process receiving the first
// screw computed from it; the loop rate counts the distinct exposures screws were computed from.
#include <algorithm>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "experiment_environment.hpp"
#include "experiment_registry.hpp"
#include "scenes.hpp"
#include "vigor/operator_tool/cell_client.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::experiments {
namespace {

using nlohmann::json;
using runtime::ChildProcess;
using runtime::ProcessSpec;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::clamp(p * (v.size() - 1), 0.0, double(v.size() - 1)))];
}

json run_rate(double camera_hz, double duration_s, int domain, unsigned seed) {
  const std::string d = source_path("deploy");
  const std::string dom = std::to_string(domain), port = std::to_string(32000 + domain);
  std::vector<std::unique_ptr<ChildProcess>> processes;
  std::mutex log_mutex;
  std::string log;
  auto start = [&](std::vector<std::string> argv) {
    processes.push_back(std::make_unique<ChildProcess>(ProcessSpec{std::move(argv),
                                                                   {},
                                                                   [&](const std::string& line) {
                                                                     std::lock_guard lock(
                                                                         log_mutex);
                                                                     log += line + "\n";
                                                                   },
                                                                   {}}));
  };
  const std::string calibration =
      "calibration_file=" + d + "/config/fixed-stereo-rig-calibration.yaml";
  const std::string patches = "patches_file=" + d + "/models/effector_patches.yaml";
  start({test::bin("robot_sim"), "--set", "link.port=" + port});
  start({test::bin("robot_gateway"), "--domain", dom, "--set", "controller.port=" + port, "--set",
         "screw.frame_id=base"});
  start({test::bin("stereo_sim"), "--domain", dom, "--config", d + "/config/fixed-stereo-cell.yaml",
         "--set", "model_file=" + d + "/models/hull_block.obj", "--set", patches, "--set",
         "prerender=true", "--set", "rate_hz=" + std::to_string(camera_hz), "--set",
         "render.seed=" + std::to_string(seed)});
  start({test::bin("marker_tracker"), "--domain", dom, "--set", calibration, "--set", patches});
  start({test::bin("ibvs_servo"), "--domain", dom, "--set", calibration, "--set", patches, "--set",
         "goal.file=/tmp/vigor_loop_rate_goal_" + dom + ".yaml"});

  runtime::Participant participant(
      runtime::ParticipantOptions{"fixed_loop_rate", domain, "", "vigor_participant"});
  operator_tool::CellClient cell(participant, "fixed_loop_rate");
  if (!test::eventually(
          [&] {
            return cell.stat("marker_tracker.left.visible") == 4 &&
                   cell.stat("marker_tracker.right.visible") == 4 && cell.command_readers() >= 2;
          },
          std::chrono::seconds(30))) {
    throw std::runtime_error("the cell did not come up\n" + log);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  cell.send(msg::OP_TEACH, "ibvs_servo");
  if (!test::eventually([&] { return cell.stat("ibvs_servo.has_goal") == 1; })) {
    throw std::runtime_error("TEACH failed\n" + log);
  }
  std::mutex mutex;
  std::map<std::int64_t, double> first_screw_ms;  // exposure stamp -> latency
  bool measuring = false;
  runtime::Subscriber<msg::VelocityScrew> screws(
      participant, "robot/cmd_screw", runtime::QosKind::kCommand,
      [&](const msg::VelocityScrew& m, const runtime::SampleMeta&) {
        const std::int64_t now = runtime::now_ns();
        std::lock_guard lock(mutex);
        if (!measuring || m.source_image_stamp_ns() <= 0) return;
        first_screw_ms.try_emplace(m.source_image_stamp_ns(),
                                   (now - m.source_image_stamp_ns()) * 1e-6);
      });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  {
    std::lock_guard lock(mutex);
    measuring = true;
  }
  const std::int64_t t0 = runtime::now_ns();
  std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(duration_s * 1e3)));
  std::vector<double> latencies;
  {
    std::lock_guard lock(mutex);
    measuring = false;
    for (const auto& [stamp, ms] : first_screw_ms) {
      if (stamp >= t0) latencies.push_back(ms);
    }
  }
  const double unpaired = cell.stat("ibvs_servo.unpaired");
  const double paired = cell.stat("ibvs_servo.paired");
  for (auto it = processes.rbegin(); it != processes.rend(); ++it) (*it)->stop();
  return {{"experiment", "fixed_loop_rate"},
          {"camera_hz", camera_hz},
          {"loop_hz", latencies.size() / duration_s},
          {"latency_p50_ms", percentile(latencies, 0.5)},
          {"latency_p99_ms", percentile(latencies, 0.99)},
          {"latency_max_ms", percentile(latencies, 1.0)},
          {"exposures", latencies.size()},
          {"paired", paired},
          {"unpaired", unpaired},
          {"duration_s", duration_s}};
}

json fixed_loop_rate(const ExperimentOptions& o) {
  default_process_environment();
  const int domain = test::domain_id();
  json lines = json::array();
  for (double hz : {25.0, 50.0, 100.0}) {
    const double s = o.parameter("seed");
    json line = run_rate(hz, o.parameter("duration_s"), domain, s > 0 ? unsigned(s) : o.seed);
    line["parameters"] = o.parameters_json();
    lines.push_back(line);
  }
  return lines;
}

const Registration registration{
    "fixed_loop_rate",
    {"the fixed-stereo loop's rate and image -> screw latency at 25, 50 and 100 Hz cameras "
     "(processes; pre-rendered frames)",
     fixed_loop_rate,
     {{"duration_s", {20, "seconds measured at each camera rate"}},
      {"seed", {0, "seed of the rendered sensor noise (0: --seed)"}}}}};

}  // namespace
}  // namespace vigor::experiments
