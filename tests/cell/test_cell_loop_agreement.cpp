// Issue 4: "an experiment may run the pipeline in one process through the same libraries,
// provided the multi-process cell gives figures within 20 % of it". One point: the demo's offset
// start (eye_in_hand_demo's default --offset-deg), no injected errors, run first in one process
// in simulated time (tests/experiments/cell_loop.hpp, the parameters of
// deploy/cell-eye-in-hand.yaml) and then as the multi-process cell (`vigor launch` of the cell
// and demo files, every component its own process). The times to converge must agree within
// 20 % of the cell's figure. The final errors (flange, from the joints, as the demo reports them)
// must agree within 20 % or within the servo's convergence band seen at the flange, whichever is
// larger: the demo stops once the servo has reported convergence (0.1 mm, 0.05 deg of the camera
// pose) for 0.5 s, so where in that band a run ends is chance. Three cell runs of the same
// command ended 0.09, 0.16 and 0.17 mm off (0.014-0.030 deg); the in-process point is one draw
// from the same band, and a 0.05 mm floor failed against the 0.09 mm run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>

#include "cell_config.hpp"
#include "cell_loop.hpp"
#include "cell_protocol.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor;

namespace {

constexpr double kRelative = 0.20;
experiments::CellLoopConfig cell_config() {
  return experiments::load_cell_config(test::source_dir() + "/deploy/cell-eye-in-hand.yaml");
}

// The servo's convergence band as a flange error: translation t + r * |camera <- flange|.
double band_mm(const experiments::CellLoopConfig& c) {
  const double lever = c.cell.model().camera_from_flange.translation().norm();
  return (c.gains.converged_translation_m + c.gains.converged_rotation_rad * lever) * 1e3;
}
double band_deg(const experiments::CellLoopConfig& c) {
  return c.gains.converged_rotation_rad * 180 / M_PI;
}

nlohmann::json run_in_process() {
  experiments::CellLoop cell(cell_config());
  return experiments::run_demo(cell, {5, 4, -5, 6, 7, 9});  // eye_in_hand_demo's defaults
}

nlohmann::json run_cell(std::string& log) {
  const auto run_dir =
      std::filesystem::temp_directory_path() / ("vigor_cell_agreement_" + std::to_string(getpid()));
  std::filesystem::create_directories(run_dir);
  std::mutex mutex;
  std::string result;
  runtime::ChildProcess launch(runtime::ProcessSpec{
      {test::bin("vigor"), "launch", test::source_dir() + "/deploy/cell-eye-in-hand.yaml",
       test::source_dir() + "/deploy/demo-eye-in-hand.yaml", "--domain",
       std::to_string(test::domain_id())},
      {{"VIGOR_RUN_DIR", run_dir.string()},
       {"VIGOR_CONTROLLER_PORT", std::to_string(31000 + test::domain_id())}},
      [&](const std::string& line) {
        std::lock_guard lock(mutex);
        log += line + "\n";
        const auto brace = line.find("{\"experiment\"");
        if (brace != std::string::npos) result = line.substr(brace);
      },
      {}});
  const auto status = launch.wait_for(std::chrono::seconds(240));
  std::lock_guard lock(mutex);
  if (!status) return {};
  std::filesystem::remove_all(run_dir);
  return result.empty() ? nlohmann::json{} : nlohmann::json::parse(result);
}

// |in_process - cell| within kRelative of the cell's figure, or within `floor`.
void expect_agree(const nlohmann::json& in_process, const nlohmann::json& cell,
                  const std::string& key, double floor) {
  const double a = in_process[key].get<double>(), b = cell[key].get<double>();
  const double allowed = std::max(kRelative * std::abs(b), floor);
  EXPECT_LE(std::abs(a - b), allowed)
      << key << ": in-process " << a << ", cell " << b << " (allowed difference " << allowed << ")";
}

}  // namespace

TEST(CellLoopAgreement, InProcessLoopMatchesTheMultiProcessCellAtTheDemoPoint) {
  const nlohmann::json in_process = run_in_process();
  std::cout << "in-process: " << in_process.dump() << std::endl;
  ASSERT_TRUE(in_process["converged"].get<bool>()) << in_process.dump();

  std::string log;
  const nlohmann::json cell = run_cell(log);
  ASSERT_FALSE(cell.is_null()) << "the cell's demo gave no result line\n" << log;
  std::cout << "cell:       " << cell.dump() << std::endl;
  ASSERT_TRUE(cell["converged"].get<bool>()) << log;

  // The same start: both read the taught joints and add the same offsets.
  EXPECT_NEAR(in_process["start_offset_mm"].get<double>(), cell["start_offset_mm"].get<double>(),
              0.5);
  expect_agree(in_process, cell, "seconds", 0);
  const experiments::CellLoopConfig config = cell_config();
  expect_agree(in_process, cell, "final_error_mm", band_mm(config));
  expect_agree(in_process, cell, "final_error_deg", band_deg(config));
}
