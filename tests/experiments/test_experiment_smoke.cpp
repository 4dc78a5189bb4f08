// `vigor_experiment tracker_sequence --frames 60 --json` as a process: a short run of the moving
// sequence (with its noise, clutter and occlusion) must track and never report a wrong pose as
// good. Correctness only: no timing figure is checked.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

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

TEST(ExperimentSmoke, UnknownExperimentIsRefused) {
  const ProcessResult run = run_process(bin_dir() + "/vigor_experiment no_such_thing 2>&1");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("no_such_thing"), std::string::npos) << run.output;
}

TEST(ExperimentSmoke, BadParameterSettingsAreRefusedNamingThem) {
  ProcessResult run = run_process(bin_dir() +
                                  "/vigor_experiment eye_in_hand_repeatability --set no_such=1 2>&1");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("no parameter 'no_such'"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("hand_eye_mm"), std::string::npos) << "lists the known ones";
  run = run_process(bin_dir() + "/vigor_experiment eye_in_hand_repeatability --set settle_s=nan 2>&1");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("not a finite number"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace vigor::experiments
