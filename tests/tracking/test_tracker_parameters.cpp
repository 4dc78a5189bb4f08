#include <gtest/gtest.h>

#include "vigor/edge_tracker/tracker_parameters.hpp"

namespace vigor::edge_tracker {
namespace {

TEST(TrackerParameters, DefaultsComeFromTheStructsAndYamlOverridesThem) {
  runtime::Parameters parameters("edge_tracker");
  EdgeTrackerConfig config;
  config.search.range_px = 99;  // overwritten by the declared default
  declare_tracker_parameters(parameters, config);
  EXPECT_EQ(config.search.range_px, EdgeSearchConfig{}.range_px);
  parameters.load_string(
      "tracker:\n  search:\n    range_px: 20\n  solver:\n    estimate_intrinsics: true\n",
      "test.yaml");
  EXPECT_EQ(config.search.range_px, 20);
  EXPECT_TRUE(config.solver.estimate_intrinsics);
  parameters.set_override("tracker.quality.max_projection_angle_deg=30");
  EXPECT_DOUBLE_EQ(config.quality.max_projection_angle_deg, 30.0);
  EXPECT_NE(parameters.defaults_as_yaml().find("spacing_px"), std::string::npos);
}

TEST(TrackerParameters, OutOfRangeValuesAreRefusedWithTheKey) {
  runtime::Parameters parameters("edge_tracker");
  EdgeTrackerConfig config;
  declare_tracker_parameters(parameters, config);
  try {
    parameters.load_string("tracker:\n  search:\n    range_px: 0\n", "bad.yaml");
    FAIL() << "accepted range_px 0";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("tracker.search.range_px"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("bad.yaml:3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vigor::edge_tracker
