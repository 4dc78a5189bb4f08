// The plotting module: nice ticks, and data drawn where the axes say it is.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vigor/plot_tool/chart.hpp>
#include <vigor/plot_tool/ticks.hpp>

namespace vigor::plot_tool {
namespace {

TEST(Ticks, NiceStepsCoverTheRange) {
  const Ticks t = nice_ticks(0.0, 10.0, 6, true);
  EXPECT_DOUBLE_EQ(t.step, 2.0);
  ASSERT_EQ(t.values.size(), 6u);
  EXPECT_DOUBLE_EQ(t.values.front(), 0.0);
  EXPECT_DOUBLE_EQ(t.values.back(), 10.0);
  EXPECT_EQ(t.decimals, 0);

  const Ticks inside = nice_ticks(0.13, 0.87, 5, false);
  EXPECT_DOUBLE_EQ(inside.step, 0.2);
  EXPECT_NEAR(inside.values.front(), 0.2, 1e-12);
  EXPECT_NEAR(inside.values.back(), 0.8, 1e-12);
  EXPECT_EQ(inside.decimals, 1);

  const Ticks extended = nice_ticks(-3.7, 41.2, 6, true);
  EXPECT_LE(extended.values.front(), -3.7);
  EXPECT_GE(extended.values.back(), 41.2);
  EXPECT_DOUBLE_EQ(extended.step, 10.0);
}

TEST(Ticks, QuarterStepsNeedTwoDecimalsAndNoNegativeZero) {
  const Ticks t = nice_ticks(-0.5, 0.5, 5, true);
  EXPECT_DOUBLE_EQ(t.step, 0.25);
  EXPECT_EQ(t.decimals, 2);
  EXPECT_EQ(tick_label(t.values[2], t.decimals), "0.00");
  EXPECT_EQ(tick_label(-0.25, 2), "-0.25");
}

TEST(Ticks, ConstantRangeGetsARangeOfItsOwn) {
  const Ticks t = nice_ticks(5.0, 5.0, 5, true);
  EXPECT_LT(t.values.front(), 5.0);
  EXPECT_GT(t.values.back(), 5.0);
}

TEST(Ticks, LogTicksAtDecades) {
  const auto t = log_ticks(1e-3, 1e2);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_DOUBLE_EQ(t.front(), 1e-3);
  EXPECT_DOUBLE_EQ(t.back(), 1e2);
  EXPECT_EQ(log_ticks(1, 100).size(), 7u);  // 1 2 5 10 20 50 100 in under three decades
}

bool near_colour(const cv::Mat& image, double x, double y, const Color& c, int radius = 2) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const cv::Point p(static_cast<int>(std::lround(x)) + dx,
                        static_cast<int>(std::lround(y)) + dy);
      if (p.x < 0 || p.y < 0 || p.x >= image.cols || p.y >= image.rows) continue;
      const cv::Vec3b v = image.at<cv::Vec3b>(p);
      if (std::abs(v[0] - c[0]) + std::abs(v[1] - c[1]) + std::abs(v[2] - c[2]) < 60) return true;
    }
  }
  return false;
}

TEST(Chart, AStepIsDrawnAtItsTime) {
  Figure figure({800, 400}, "step");
  Chart& chart = figure.panel(0, 0);
  Series step{"step", {}, {}, palette(3)};
  for (int i = 0; i <= 100; ++i) {
    const double t = i * 0.1;
    step.x.push_back(t);
    step.y.push_back(t < 6.0 ? 1.0 : 5.0);
  }
  chart.x_range(0, 10).add(std::move(step));
  const cv::Mat image = figure.render();
  ASSERT_EQ(image.size(), cv::Size(800, 400));
  const Axes& a = figure.axes().at(0);
  EXPECT_LE(a.y_min, 1.0);
  EXPECT_GE(a.y_max, 5.0);
  EXPECT_TRUE(near_colour(image, a.to_px_x(2.0), a.to_px_y(1.0), palette(3)));
  EXPECT_TRUE(near_colour(image, a.to_px_x(8.0), a.to_px_y(5.0), palette(3)));
  EXPECT_FALSE(near_colour(image, a.to_px_x(8.0), a.to_px_y(1.0), palette(3)));
  // Along the row half-way up, the curve is only where the step is.
  const int row = static_cast<int>(std::lround(a.to_px_y(3.0)));
  std::vector<int> columns;
  for (int x = a.plot.x + 1; x < a.plot.x + a.plot.width - 1; ++x) {
    if (near_colour(image, x, row, palette(3), 0)) columns.push_back(x);
  }
  ASSERT_FALSE(columns.empty());
  const double step_px = a.to_px_x(5.95);
  for (int x : columns) EXPECT_NEAR(x, step_px, 4.0);
}

TEST(Chart, NaNBreaksTheLineAndStackedPanelsLineUp) {
  Figure figure({900, 600}, "", 2, 1);
  Series gap{"a series with a long label", {0, 1, 2, 3, 4}, {1, 1, NAN, 1, 1}, palette(0)};
  figure.panel(0, 0).x_range(0, 4).y_range(0, 2).add(std::move(gap));
  figure.panel(1, 0).x_range(0, 4).add(Series{"b", {0, 4}, {0, 1}, palette(1)});
  const cv::Mat image = figure.render();
  const Axes& top = figure.axes()[0];
  const Axes& bottom = figure.axes()[1];
  EXPECT_EQ(top.plot.x, bottom.plot.x);
  EXPECT_EQ(top.plot.width, bottom.plot.width);  // the wider legend sets both margins
  EXPECT_TRUE(near_colour(image, top.to_px_x(0.5), top.to_px_y(1.0), palette(0), 1));
  EXPECT_FALSE(near_colour(image, top.to_px_x(2.0), top.to_px_y(1.0), palette(0), 1));
}

TEST(Chart, BandsMarkTheStripUnderThePlot) {
  Figure figure({800, 300}, "");
  Chart& chart = figure.panel(0, 0);
  const Color red{40, 40, 220};
  chart.x_range(0, 10).add(Series{"", {0, 10}, {0, 1}, palette(0)});
  chart.add(Band{6, 10, "fault", red, true}).add(Marker{6, "stop", red});
  const cv::Mat image = figure.render();
  const Axes& a = figure.axes()[0];
  const int strip = a.plot.y + a.plot.height + 6;
  EXPECT_TRUE(near_colour(image, a.to_px_x(8), strip, red, 0));
  EXPECT_FALSE(near_colour(image, a.to_px_x(3), strip, red, 1));
}

TEST(Chart, YDownPutsTheFirstRowAtTheTop) {
  Figure figure({600, 600}, "");
  figure.panel(0, 0).x_range(0, 640).y_range(0, 480).y_down().add(
      Series{"", {100}, {50}, palette(2), Style::kMarkers});
  const cv::Mat image = figure.render();
  const Axes& a = figure.axes()[0];
  EXPECT_LT(a.to_px_y(50), a.to_px_y(400));
  EXPECT_TRUE(near_colour(image, a.to_px_x(100), a.to_px_y(50), palette(2), 1));
}

}  // namespace
}  // namespace vigor::plot_tool
