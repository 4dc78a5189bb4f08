#include <algorithm>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "text.hpp"
#include "vigor/plot_tool/chart.hpp"

namespace vigor::plot_tool {

using namespace detail;  // the text style

Figure::Figure(cv::Size size, std::string title, int rows, int cols)
    : size_(size), title_(std::move(title)), rows_(std::max(1, rows)), cols_(std::max(1, cols)) {}

Chart& Figure::panel(int row, int col, int row_span, int col_span) {
  cells_.push_back({row, col, row_span, col_span, std::make_unique<Chart>()});
  return *cells_.back().chart;
}

cv::Mat Figure::render() {
  cv::Mat canvas(size_, CV_8UC3, kBackground);
  int top = 6;
  if (!title_.empty()) {
    const cv::Size s = text_size(title_, kFigureTitleText);
    cv::putText(canvas, title_, {(size_.width - s.width) / 2, 8 + s.height}, kFont,
                kFigureTitleText, kBlack, 1, cv::LINE_AA);
    top = 16 + s.height;
  }
  const double cell_w = static_cast<double>(size_.width) / cols_;
  const double cell_h = static_cast<double>(size_.height - top) / rows_;
  const auto area_of = [&](const Cell& c) {
    return cv::Rect(static_cast<int>(c.col * cell_w), top + static_cast<int>(c.row * cell_h),
                    static_cast<int>(c.col_span * cell_w), static_cast<int>(c.row_span * cell_h));
  };
  // Panels starting at the same grid column share the widest tick-label margin, and panels
  // ending at the same one the widest legend: stacked time axes line up.
  std::map<int, int> left_by_column, right_by_column;
  for (const auto& c : cells_) {
    int& l = left_by_column[c.col];
    l = std::max(l, c.chart->left_margin(area_of(c)));
    int& r = right_by_column[c.col + c.col_span];
    r = std::max(r, c.chart->legend_width());
  }
  axes_.clear();
  for (const auto& c : cells_) {
    axes_.push_back(c.chart->draw(canvas, area_of(c), left_by_column[c.col],
                                  right_by_column[c.col + c.col_span]));
  }
  return canvas;
}

void Figure::save(const std::filesystem::path& file) {
  const cv::Mat image = render();
  bool written = false;
  try {
    written = cv::imwrite(file.string(), image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write " + file.string() + ": " + e.what());
  }
  if (!written) throw std::runtime_error("cannot write " + file.string());
}

}  // namespace vigor::plot_tool
