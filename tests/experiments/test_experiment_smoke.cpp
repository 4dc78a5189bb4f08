// `vigor_experiment tracker_sequence --frames 60 --json` as a process: a short run of the moving
// sequence (with its noise, clutter and occlusion) must track and never report a wrong pose as
// good. Correctness only: no timing figure is checked.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "run_process.hpp"

namespace vigor::experiments {
namespace {

TEST(ExperimentSmoke, ShortTrackerSequenceTracksWithoutFalseGood) {
  const ProcessResult run =
      run_process(bin_dir() + "/vigor_experiment tracker_sequence --frames 60 --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto result = nlohmann::json::parse(run.output);
  std::printf("%s\n", result.dump().c_str());
  EXPECT_EQ(result.at("experiment"), "tracker_sequence");
  EXPECT_EQ(result.at("frames"), 60);
  EXPECT_GT(result.at("success_rate").get<double>(), 0.9);
  EXPECT_EQ(result.at("false_good").get<int>(), 0);
  EXPECT_LT(result.at("mean_translation_mm").get<double>(), 2.0);
}

// fixed_homography_convergence in short (2 runs): the goal through H from 12 well-spread targets
// lands within 1 mm with the rig rigid and re-pointed, where the Euclidean baseline, whose
// calibration no longer holds for the re-pointed rig, misses; five targets are refused.
TEST(ExperimentSmoke, ShortHomographyConvergence) {
  const ProcessResult run =
      run_process(bin_dir() + "/vigor_experiment fixed_homography_convergence --runs 2 --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::istringstream lines(run.output);
  std::string line;
  int checked = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    if (j.contains("summary")) {
      EXPECT_GT(j.at("detector_sigma_px").get<double>(), 0.0);
      continue;
    }
    const std::string method = j.at("method"), rig = j.at("rig"), spread = j.at("spread");
    const int points = j.at("points");
    if (method == "projective" && points == 5) {
      EXPECT_EQ(j.at("runs"), 0) << line;
      ++checked;
    }
    if (points == 12 && spread == "well") {
      ASSERT_EQ(j.at("runs"), 2) << line;
      const double mm = j.at("cartesian_mm");
      if (method == "projective") {
        EXPECT_LT(mm, 1.0) << line;
      } else if (rig == "repointed") {
        EXPECT_GT(mm, 1.0) << line;
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 8) << run.output;
}

// tracker_speed_limit: predicting the motion lets the tracker follow a faster camera, and the
// joints' motion the fastest (deterministic renders: the same speeds on every machine).
TEST(ExperimentSmoke, PredictionRaisesTheTrackersSpeedLimit) {
  const ProcessResult run = run_process(bin_dir() + "/vigor_experiment tracker_speed_limit --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::istringstream lines(run.output);
  std::string line;
  std::map<std::string, double> max_rad_s;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    max_rad_s[j.at("prediction")] = j.at("max_rad_s");
  }
  ASSERT_EQ(max_rad_s.size(), 3u) << run.output;
  // The cell's servo clamp (0.35 rad/s) is followed with the default prediction, with margin.
  EXPECT_GE(max_rad_s["constant_velocity"], 0.7) << run.output;
  EXPECT_GT(max_rad_s["constant_velocity"], max_rad_s["none"]) << run.output;
  EXPECT_GT(max_rad_s["joints"], max_rad_s["constant_velocity"]) << run.output;
}

TEST(ExperimentSmoke, UnknownExperimentIsRefused) {
  const ProcessResult run = run_process(bin_dir() + "/vigor_experiment no_such_thing 2>&1");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("no_such_thing"), std::string::npos) << run.output;
}

TEST(ExperimentSmoke, BadParameterSettingsAreRefusedNamingThem) {
  ProcessResult run =
      run_process(bin_dir() + "/vigor_experiment eye_in_hand_repeatability --set no_such=1 2>&1");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("no parameter 'no_such'"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("hand_eye_mm"), std::string::npos) << "lists the known ones";
  run = run_process(bin_dir() +
                    "/vigor_experiment eye_in_hand_repeatability --set settle_s=nan 2>&1");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("not a finite number"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace vigor::experiments
