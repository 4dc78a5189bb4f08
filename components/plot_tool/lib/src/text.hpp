#pragma once
// The text style of every chart and figure: OpenCV's Hershey sans-serif (ASCII only), antialiased.
#include <opencv2/imgproc.hpp>
#include <string>

#include "vigor/plot_tool/chart.hpp"

namespace vigor::plot_tool::detail {

inline constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
inline constexpr double kSmallText = 0.42;  // ticks, legend, marker labels
inline constexpr double kTitleText = 0.55;  // panel titles
inline constexpr double kFigureTitleText = 0.7;

inline cv::Size text_size(const std::string& text, double scale, int* baseline = nullptr) {
  int b = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, 1, &b);
  if (baseline) *baseline = b;
  return s;
}

inline void put_text(cv::Mat& canvas, const std::string& text, cv::Point origin, double scale,
                     const Color& colour = kBlack) {
  cv::putText(canvas, text, origin, kFont, scale, colour, 1, cv::LINE_AA);
}

}  // namespace vigor::plot_tool::detail
