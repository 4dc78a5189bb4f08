// The goal through the projective homography with the rig behind GigE Vision
// (cell-fixed-stereo-gige.yaml + demo-fixed-stereo-gige.yaml): the workpiece moved and the rig
// swung in both gige_sim instances (OP_SIM_DISPLACE), the frames through Aravis, goal_transfer's
// goal, the servo home; judged against the truth. In a network namespace of the test's own whose
// lo carries 127.0.0.2 and 127.0.0.3 (root, else skipped). Its own binary: entering the namespace
// needs a process with one thread.
#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vigor/runtime/process.hpp"
#include "vigor/test/loopback_namespace.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor;
using test::source_dir;

namespace {

TEST(FixedStereoGigeCell, ReachesTheTaughtPoseOnAMovedWorkpieceThroughGigEVision) {
  const std::string no_namespace = test::enter_loopback_namespace({"127.0.0.2", "127.0.0.3"});
  if (!no_namespace.empty()) GTEST_SKIP() << no_namespace;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vigor_stereo_gige_transfer_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  std::mutex mutex;
  std::string all, result;
  runtime::ChildProcess launch(runtime::ProcessSpec{
      {test::bin("vigor"), "launch", source_dir() + "/deploy/cell-fixed-stereo-gige.yaml",
       source_dir() + "/deploy/demo-fixed-stereo-gige.yaml", "--domain",
       std::to_string(test::domain_id())},
      {{"VIGOR_RUN_DIR", dir.string()},
       {"VIGOR_CONTROLLER_PORT", std::to_string(31000 + test::domain_id())}},
      [&](const std::string& line) {
        std::lock_guard lock(mutex);
        all += line + "\n";
        const auto brace = line.find("{\"experiment\"");
        if (brace != std::string::npos) result = line.substr(brace);
      },
      {}});
  const auto status = launch.wait_for(std::chrono::seconds(240));
  ASSERT_TRUE(status.has_value()) << "the demo did not finish\n" << all;
  std::lock_guard lock(mutex);
  ASSERT_FALSE(result.empty()) << all;
  const auto j = nlohmann::json::parse(result);
  EXPECT_EQ(j["goal"], "transfer");
  EXPECT_TRUE(j["converged"].get<bool>()) << all;
  EXPECT_LT(j["goal_sigma_px"].get<double>(), 0.5) << result;
  EXPECT_LT(j["final_error_px"].get<double>(), 0.1) << result;
  EXPECT_LT(j["cartesian_error_mm"].get<double>(), 1.0) << result;
  EXPECT_LT(j["joint_error_max_deg"].get<double>(), 0.1) << result;
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << all;
  // Both cameras' worlds moved, each in its own process.
  for (const std::string p : {"gige_sim_left", "gige_sim_right"}) {
    bool moved = false;
    std::istringstream lines(all);
    for (std::string line; std::getline(lines, line);) {
      moved = moved || (line.find("[" + p + "]") != std::string::npos &&
                        line.find("the part moved by") != std::string::npos);
    }
    EXPECT_TRUE(moved) << p << " did not move the part\n" << all;
  }
}

}  // namespace
