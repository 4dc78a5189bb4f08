// The short form of `vigor_experiment crash_recovery` (issue 12) as a process: the launched
// eye-in-hand cell, each component SIGKILLed a few times and restarted by the launcher, then the
// launcher itself. Every restarted component must hear its inputs within 2 s of its restart, and
// the children of a killed launcher must stop cleanly and a new launcher take over.
//
// PoseServoKilledTenTimes is the failure of issue 12 as it was seen: after 4-10 SIGKILLs within
// a minute the next pose_servo never heard tracker/pose (the launcher's shared-memory port locks,
// inherited by every child, made Fast DDS take a dead reader's port as alive). It fails with the
// close-on-exec of runtime::ChildProcess removed.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "run_process.hpp"

namespace vigor::experiments {
namespace {

std::vector<nlohmann::json> run_lines(const std::string& arguments) {
  const ProcessResult run =
      run_process(bin_dir() + "/vigor_experiment crash_recovery --json " + arguments);
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::vector<nlohmann::json> lines;
  std::istringstream in(run.output);
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    std::printf("%s\n", line.c_str());
    lines.push_back(nlohmann::json::parse(line));
  }
  return lines;
}

TEST(CrashRecovery, PoseServoKilledTenTimesHearsTrackerPoseEveryTime) {
  const auto lines =
      run_lines("--runs 10 --set only=5 --set min_interval_s=1 --set max_interval_s=3");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].at("component"), "pose_servo");
  EXPECT_EQ(lines[0].at("cycles"), 10);
  EXPECT_EQ(lines[0].at("recovered"), 10) << lines[0].dump();
}

TEST(CrashRecovery, EveryComponentAndTheLauncherRecover) {
  const auto lines =
      run_lines("--runs 3 --set launcher_cycles=2 --set min_interval_s=1.5 --set max_interval_s=3");
  ASSERT_EQ(lines.size(), 6u);
  const std::vector<std::string> expected = {"robot_sim",    "robot_gateway", "sim_camera",
                                             "edge_tracker", "pose_servo",    "launcher"};
  for (size_t i = 0; i < lines.size(); ++i) {
    const auto& l = lines[i];
    EXPECT_EQ(l.at("component"), expected[i]);
    const int cycles = i + 1 == lines.size() ? 2 : 3;
    EXPECT_EQ(l.at("cycles"), cycles);
    EXPECT_EQ(l.at("recovered"), cycles) << l.dump();
    EXPECT_LE(l.at("max_recovery_s").get<double>(), i + 1 == lines.size() ? 60.0 : 2.0);
  }
  EXPECT_EQ(lines.back().at("children_stopped_cleanly"), 2) << lines.back().dump();
}

}  // namespace
}  // namespace vigor::experiments
