#include <gtest/gtest.h>

#include "vigor/edge_tracker/polarity_memory.hpp"
#include "vigor/edge_tracker/robust_weights.hpp"

namespace vigor::edge_tracker {
namespace {

TEST(RobustWeights, TukeyBiweight) {
  EXPECT_DOUBLE_EQ(tukey_weight(0, 2), 1.0);
  EXPECT_DOUBLE_EQ(tukey_weight(1, 2), 0.5625);  // (1 - 1/4)^2
  EXPECT_DOUBLE_EQ(tukey_weight(-1, 2), 0.5625);
  EXPECT_DOUBLE_EQ(tukey_weight(2, 2), 0.0);
  EXPECT_DOUBLE_EQ(tukey_weight(50, 2), 0.0);
}

TEST(RobustWeights, MadSigmaIgnoresOutliersAndIsFloored) {
  std::vector<double> r = {-1, -0.5, 0, 0.5, 1, 100, -300};
  // median 0; |r| sorted: 0 .5 .5 1 1 100 300 -> MAD 1
  EXPECT_NEAR(robust_sigma(r, 0.1), 1.4826, 1e-12);
  EXPECT_DOUBLE_EQ(robust_sigma({0, 0, 0, 0}, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(robust_sigma({}, 0.7), 0.7);
  // Even count: median of deviations averages the middle two.
  EXPECT_NEAR(robust_sigma({1, 2, 3, 4}, 0), 1.4826 * 1.0, 1e-12);
}

TEST(PolarityMemory, LearnsAfterConsistentFramesAndForgetsWhenContradicted) {
  PolarityMemory memory;
  EXPECT_EQ(memory.expected(3), 0);
  memory.observe(3, 10, 0);
  EXPECT_EQ(memory.expected(3), 0);  // one frame is not enough
  memory.observe(3, 9, 1);
  memory.observe(3, 10, 0);
  memory.observe(3, 10, 0);
  EXPECT_EQ(memory.expected(3), +1);
  memory.observe(5, 0, 8);
  memory.observe(5, 0, 8);
  memory.observe(5, 0, 8);
  EXPECT_EQ(memory.expected(5), -1);
  EXPECT_EQ(memory.known_edges(), 2);
  // The lighting flips: the vote decays and the edge becomes unknown again.
  memory.observe(3, 0, 10);
  EXPECT_EQ(memory.expected(3), 0);
  memory.observe(3, 0, 0);  // no matches: no change
  memory.clear();
  EXPECT_EQ(memory.expected(5), 0);
}

}  // namespace
}  // namespace vigor::edge_tracker
