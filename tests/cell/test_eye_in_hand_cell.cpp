// The whole eye-in-hand cell, every component in its own process (robot_sim over TCP, gateway,
// simulated camera, tracker, servo) driven through the paper's experiment by eye_in_hand_demo:
// teach, move >= 5 cm / 10 deg away, arm, servo home. Judged on the robot's own joint positions.
#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>

#include "vigor/runtime/process.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor::runtime;

TEST(EyeInHandCell, ServoesHomeFromAnOffsetStartWithinTolerance) {
  const auto run_dir = std::filesystem::temp_directory_path() /
                       ("vigor_cell_" + std::to_string(getpid()));
  std::filesystem::create_directories(run_dir);
  std::mutex mutex;
  std::string all, result;
  ChildProcess launch(ProcessSpec{
      {vigor::test::bin("vigor"), "launch", vigor::test::source_dir() + "/deploy/cell-eye-in-hand.yaml",
       vigor::test::source_dir() + "/deploy/demo-eye-in-hand.yaml", "--domain",
       std::to_string(vigor::test::domain_id())},
      {{"VIGOR_RUN_DIR", run_dir.string()},
       // A port of its own, so that a controller left running elsewhere cannot answer.
       {"VIGOR_CONTROLLER_PORT", std::to_string(31000 + vigor::test::domain_id())}},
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
  EXPECT_TRUE(j["converged"].get<bool>()) << all;
  EXPECT_GE(j["start_offset_mm"].get<double>(), 50.0);
  EXPECT_GE(j["start_offset_deg"].get<double>(), 10.0);
  EXPECT_LT(j["final_error_mm"].get<double>(), 0.5) << result;
  EXPECT_LT(j["final_error_deg"].get<double>(), 0.1) << result;
  EXPECT_LT(j["seconds"].get<double>(), 60.0) << result;
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << all;
  // Every process stopped cleanly at the end (the launcher says so for each).
  for (const char* p : {"robot_sim", "robot_gateway", "sim_camera", "edge_tracker", "pose_servo"}) {
    EXPECT_NE(all.find(std::string("'") + p + "' stopped cleanly"), std::string::npos) << p;
  }
}
