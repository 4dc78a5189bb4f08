// The 1-D search along the normal (§2.2.1) on drawn edges.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>

#include "synthetic_images.hpp"
#include "vigor/edge_tracker/edge_search.hpp"

namespace vigor::edge_tracker {
namespace {

TEST(EdgeSearch, FindsDrawnEdgeToFiveHundredthsOfAPixel) {
  const EdgeSearch search;
  double worst = 0;
  for (const double angle_deg : {0.0, 13.0, 30.0, 45.0, 71.0, 90.0, 138.0, 200.0}) {
    const double a = angle_deg * std::numbers::pi / 180;
    const Eigen::Vector2d normal(std::cos(a), std::sin(a));
    for (const double sub : {0.0, 0.13, 0.25, 0.37, 0.5, 0.71, 0.9}) {
      const Eigen::Vector2d edge_point(50.0 + sub, 50.0 - 0.6 * sub);
      const cv::Mat image =
          testing::render_half_plane(100, 100, edge_point, normal, 190, 40);
      // Search from a node 3.4 px off the edge, along the normal.
      const Eigen::Vector2d node = edge_point - 3.4 * normal;
      const auto hypotheses = search.search(image, node, normal);
      ASSERT_FALSE(hypotheses.empty()) << angle_deg << " " << sub;
      const double error = std::abs(hypotheses[0].offset - 3.4);
      worst = std::max(worst, error);
      EXPECT_LT(error, 0.05) << "angle " << angle_deg << " sub-pixel " << sub;
      EXPECT_EQ(hypotheses[0].polarity(), +1);  // brighter along +normal
      // A step of 150 through a derivative-of-Gaussian (sigma 1): peak ~ 150 / sqrt(2 pi).
      EXPECT_NEAR(hypotheses[0].gradient, 150 / std::sqrt(2 * std::numbers::pi), 15);
    }
  }
  RecordProperty("worst_error_px", std::to_string(worst));
}

TEST(EdgeSearch, NoisyEdgeStaysAccurate) {
  const EdgeSearch search;
  std::mt19937 rng(3);
  const Eigen::Vector2d normal = Eigen::Vector2d(1, 0.4).normalized();
  double sum_sq = 0;
  int count = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector2d edge_point(50.3, 49.8);
    cv::Mat image = testing::render_half_plane(100, 100, edge_point, normal, 170, 60);
    cv::Mat noise(image.size(), CV_16SC1);
    cv::randn(noise, 0, 2.0);
    cv::theRNG().state = rng();
    cv::Mat noisy;
    image.convertTo(noisy, CV_16SC1);
    noisy += noise;
    noisy.convertTo(image, CV_8UC1);
    const auto hypotheses = search.search(image, edge_point + 2.0 * normal, normal);
    ASSERT_FALSE(hypotheses.empty());
    const double error = hypotheses[0].offset + 2.0;
    sum_sq += error * error;
    ++count;
  }
  EXPECT_LT(std::sqrt(sum_sq / count), 0.1);
}

TEST(EdgeSearch, SeveralHypothesesStrongestFirstAndPolarityFilter) {
  // A bright bar: a rising edge at x = 40.5 and a falling one at x = 46.5.
  const cv::Mat image = testing::render_polygons(
      100, 60, {{{{40.5, -5}, {46.5, -5}, {46.5, 70}, {40.5, 70}}, 200}}, 50);
  cv::Mat brighter_right = image.clone();
  const EdgeSearch search;
  const Eigen::Vector2d node(43.0, 30.0), normal(1, 0);
  auto h = search.search(image, node, normal);
  ASSERT_EQ(h.size(), 2u);
  std::sort(h.begin(), h.end(), [](auto& a, auto& b) { return a.offset < b.offset; });
  EXPECT_NEAR(h[0].offset, -2.5, 0.05);
  EXPECT_EQ(h[0].polarity(), +1);
  EXPECT_NEAR(h[1].offset, 3.5, 0.05);
  EXPECT_EQ(h[1].polarity(), -1);

  const auto rising = search.search(image, node, normal, +1);
  ASSERT_EQ(rising.size(), 1u);
  EXPECT_NEAR(rising[0].offset, -2.5, 0.05);
  const auto falling = search.search(image, node, normal, -1);
  ASSERT_EQ(falling.size(), 1u);
  EXPECT_NEAR(falling[0].offset, 3.5, 0.05);

  // Max hypotheses and the search range are respected.
  EdgeSearchConfig one;
  one.max_hypotheses = 1;
  EXPECT_EQ(EdgeSearch(one).search(image, node, normal).size(), 1u);
  EdgeSearchConfig short_range;
  short_range.range_px = 1;
  EXPECT_TRUE(EdgeSearch(short_range).search(image, node, normal).empty());
}

TEST(EdgeSearch, BlankImageAndWeakEdgesGiveNothing) {
  const EdgeSearch search;
  const cv::Mat blank(60, 60, CV_8UC1, cv::Scalar(128));
  EXPECT_TRUE(search.search(blank, {30, 30}, {0, 1}).empty());
  const cv::Mat faint = testing::render_half_plane(60, 60, {30, 30}, {1, 0}, 104, 100);
  EXPECT_TRUE(search.search(faint, {30, 30}, {1, 0}).empty());
  // Near the border the profile is clamped, not read out of bounds.
  EXPECT_NO_THROW(search.search(blank, {0.5, 59.5}, {0.7071, 0.7071}));
}

TEST(EdgeSearch, RejectsBadConfig) {
  EdgeSearchConfig bad;
  bad.range_px = 0;
  EXPECT_THROW(EdgeSearch{bad}, std::invalid_argument);
  bad = {};
  bad.smoothing_sigma_px = 0;
  EXPECT_THROW(EdgeSearch{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace vigor::edge_tracker
