#pragma once
// A small plotting module over OpenCV drawing (cv::line, cv::putText): charts with nice ticks,
// axis labels, a legend, several series, spans of the x axis drawn as a coloured strip (modes,
// states) and labelled vertical markers (events). A Figure arranges charts on a grid and writes
// a PNG. No DDS and no recording inside: vigor plot builds its figures from these.
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace vigor::plot_tool {

using Color = cv::Scalar;  // BGR, as OpenCV draws
struct Ticks;

// Distinguishable colours for series (matplotlib's "tab10"), cycling.
Color palette(std::size_t index);
inline const Color kBlack{0, 0, 0};
inline const Color kGrey{128, 128, 128};
inline const Color kBackground{255, 255, 255};

enum class Style { kLine, kMarkers, kLineAndMarkers };

struct Series {
  std::string label;  // empty: not in the legend
  std::vector<double> x;
  std::vector<double> y;  // a NaN (in x or y) breaks the line there
  Color color = palette(0);
  Style style = Style::kLine;
  int thickness = 2;
  int marker_radius = 3;
};

// A span [x0, x1] of the x axis: a strip under the plot area in its colour and, with `tint`,
// a light shade of the plot area behind the data. One legend entry per distinct label.
struct Band {
  double x0 = 0;
  double x1 = 0;
  std::string label;
  Color color = kGrey;
  bool tint = false;
};

// An event at `x`: a dashed vertical line across the plot area, its label at the top.
struct Marker {
  double x = 0;
  std::string label;
  Color color = kBlack;
};

// Bars over bins: counts[i] between edges[i] and edges[i + 1].
struct Histogram {
  std::vector<double> edges;
  std::vector<double> counts;
  std::string label;
  Color color = palette(0);
};

// Where a chart's data landed in the canvas, for tests and overlays.
struct Axes {
  cv::Rect plot;  // the plot area, in canvas pixels
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;
  bool log_y = false;
  bool y_down = false;             // image coordinates: y_min at the top
  double to_px_x(double x) const;  // canvas column of data x
  double to_px_y(double y) const;  // canvas row of data y
};

class Chart {
 public:
  Chart& title(std::string text);
  Chart& x_label(std::string text);
  Chart& y_label(std::string text);
  Chart& x_range(double low, double high);  // default: the data's extent
  Chart& y_range(double low, double high);  // default: the data's extent, to nice ticks
  Chart& log_y(bool on = true);             // values <= 0 are left out
  Chart& y_down(bool on = true);            // y grows downwards, as image rows do
  Chart& note(std::string text);            // a line of text in the top-left of the plot
  Chart& add(Series series);
  Chart& add(Band band);
  Chart& add(Marker marker);
  Chart& add(Histogram histogram);

  bool has_data() const;
  // Pixels the legend needs right of the plot area.
  int legend_width() const;
  // Pixels the y tick labels and the y label need left of the plot area drawn in `area`.
  int left_margin(const cv::Rect& area) const;
  // Draws into `area` of `canvas` with at least these margins for the labels and the legend.
  Axes draw(cv::Mat& canvas, const cv::Rect& area, int left_margin, int right_margin) const;

 private:
  struct Range {
    double low = 0, high = 1;
  };
  struct Layout {
    Axes axes;
    std::vector<double> y_ticks;
    std::vector<std::string> y_labels;
  };
  Layout layout(const cv::Rect& area, int left_margin, int right_margin) const;
  void draw_background(cv::Mat& canvas, const Layout& l, const Ticks& x_ticks) const;
  void draw_data(cv::Mat& canvas, const Axes& axes) const;
  int draw_frame(cv::Mat& canvas, const Layout& l, const Ticks& x_ticks) const;
  void draw_markers(cv::Mat& canvas, const Axes& axes) const;
  void draw_labels(cv::Mat& canvas, const cv::Rect& area, const Axes& axes, int below_axis) const;
  void draw_legend(cv::Mat& canvas, const cv::Rect& area, const Axes& axes) const;
  Range data_x_range() const;
  Range data_y_range(const Range& x) const;

  std::string title_, x_label_, y_label_;
  std::optional<Range> x_range_, y_range_;
  bool log_y_ = false;
  bool y_down_ = false;
  std::vector<std::string> notes_;
  std::vector<Series> series_;
  std::vector<Band> bands_;
  std::vector<Marker> markers_;
  std::vector<Histogram> histograms_;
};

// Charts on a rows × cols grid under a title; a chart may span several cells. Charts stacked in
// one grid column get the same legend margin, so their time axes line up.
class Figure {
 public:
  Figure(cv::Size size, std::string title, int rows = 1, int cols = 1);
  Chart& panel(int row, int col, int row_span = 1, int col_span = 1);

  cv::Mat render();
  // Renders and writes a PNG; throws std::runtime_error naming the file if it cannot.
  void save(const std::filesystem::path& file);
  // The placement of each panel (creation order), filled by render().
  const std::vector<Axes>& axes() const { return axes_; }
  cv::Size size() const { return size_; }

 private:
  struct Cell {
    int row, col, row_span, col_span;
    std::unique_ptr<Chart> chart;
  };
  cv::Size size_;
  std::string title_;
  int rows_, cols_;
  std::vector<Cell> cells_;
  std::vector<Axes> axes_;
};

}  // namespace vigor::plot_tool
