#include "vigor/plot_tool/chart.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>

#include "text.hpp"
#include "vigor/plot_tool/ticks.hpp"

namespace vigor::plot_tool {

using namespace detail;  // the text style

namespace {

constexpr int kStripHeight = 12;  // band strip under the plot area
constexpr int kLegendRow = 18;
constexpr int kSwatch = 22;
constexpr int kShift = 3;  // sub-pixel bits for lines and circles
const Color kGrid{232, 232, 232};
const Color kNoteColour{90, 90, 90};

// A white box behind a label, so a label over data stays readable.
void put_label(cv::Mat& canvas, const std::string& text, cv::Point origin, const Color& colour) {
  int baseline = 0;
  const cv::Size s = text_size(text, kSmallText, &baseline);
  cv::Rect box(origin.x - 2, origin.y - s.height - 2, s.width + 4, s.height + baseline + 3);
  box &= cv::Rect(0, 0, canvas.cols, canvas.rows);
  cv::Mat roi = canvas(box);
  cv::addWeighted(roi, 0.25, cv::Mat(roi.size(), roi.type(), kBackground), 0.75, 0, roi);
  put_text(canvas, text, origin, kSmallText, colour);
}

void put_vertical_text(cv::Mat& canvas, const std::string& text, cv::Point centre) {
  int baseline = 0;
  const cv::Size s = text_size(text, kSmallText + 0.05, &baseline);
  cv::Mat horizontal(s.height + baseline + 4, s.width + 4, canvas.type(), kBackground);
  put_text(horizontal, text, {2, s.height + 2}, kSmallText + 0.05);
  cv::Mat vertical;
  cv::rotate(horizontal, vertical, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect where(centre.x - vertical.cols / 2, centre.y - vertical.rows / 2, vertical.cols,
                 vertical.rows);
  where &= cv::Rect(0, 0, canvas.cols, canvas.rows);
  vertical(cv::Rect(0, 0, where.width, where.height)).copyTo(canvas(where));
}

cv::Scalar lighter(const Color& c, double keep) { return c * keep + kBackground * (1.0 - keep); }

// Pixel coordinates in fixed point (kShift bits), kept in a range OpenCV clips safely.
cv::Point fixed(double x, double y) {
  constexpr double kLimit = 1e6;
  const double scale = 1 << kShift;
  return {static_cast<int>(std::lround(std::clamp(x, -kLimit, kLimit) * scale)),
          static_cast<int>(std::lround(std::clamp(y, -kLimit, kLimit) * scale))};
}

void dashed_vertical(cv::Mat& canvas, int x, int y0, int y1, const Color& colour) {
  for (int y = y0; y < y1; y += 8) {
    cv::line(canvas, {x, y}, {x, std::min(y + 4, y1)}, colour, 1, cv::LINE_8);
  }
}

std::string log_tick_label(double v) {
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(v) + 1e-9)));
  return tick_label(v, decimals);
}

struct LegendEntry {
  std::string label;
  Color colour;
  enum Kind { kLine, kMarker, kBox } kind;
};

}  // namespace

Color palette(std::size_t index) {
  static const Color colours[] = {
      {180, 119, 31}, {14, 127, 255},  {44, 160, 44},   {40, 39, 214},  {189, 103, 148},
      {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23},
  };
  return colours[index % (sizeof colours / sizeof colours[0])];
}

double Axes::to_px_x(double x) const {
  return plot.x + (x - x_min) / (x_max - x_min) * (plot.width - 1);
}

double Axes::to_px_y(double y) const {
  const double f =
      log_y ? (std::log10(y) - std::log10(y_min)) / (std::log10(y_max) - std::log10(y_min))
            : (y - y_min) / (y_max - y_min);
  return plot.y + (plot.height - 1) * (y_down ? f : 1.0 - f);
}

Chart& Chart::title(std::string text) {
  title_ = std::move(text);
  return *this;
}
Chart& Chart::x_label(std::string text) {
  x_label_ = std::move(text);
  return *this;
}
Chart& Chart::y_label(std::string text) {
  y_label_ = std::move(text);
  return *this;
}
Chart& Chart::x_range(double low, double high) {
  x_range_ = Range{low, high};
  return *this;
}
Chart& Chart::y_range(double low, double high) {
  y_range_ = Range{low, high};
  return *this;
}
Chart& Chart::log_y(bool on) {
  log_y_ = on;
  return *this;
}
Chart& Chart::y_down(bool on) {
  y_down_ = on;
  return *this;
}
Chart& Chart::note(std::string text) {
  notes_.push_back(std::move(text));
  return *this;
}
Chart& Chart::add(Series series) {
  series_.push_back(std::move(series));
  return *this;
}
Chart& Chart::add(Band band) {
  bands_.push_back(std::move(band));
  return *this;
}
Chart& Chart::add(Marker marker) {
  markers_.push_back(std::move(marker));
  return *this;
}
Chart& Chart::add(Histogram histogram) {
  histograms_.push_back(std::move(histogram));
  return *this;
}

bool Chart::has_data() const {
  for (const auto& s : series_) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) return true;
    }
  }
  return !histograms_.empty();
}

Chart::Range Chart::data_x_range() const {
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  auto take = [&](double v) {
    if (!std::isfinite(v)) return;
    low = std::min(low, v);
    high = std::max(high, v);
  };
  for (const auto& s : series_) std::for_each(s.x.begin(), s.x.end(), take);
  for (const auto& h : histograms_) std::for_each(h.edges.begin(), h.edges.end(), take);
  for (const auto& b : bands_) take(b.x0), take(b.x1);
  for (const auto& m : markers_) take(m.x);
  if (low > high) return {0, 1};
  return {low, high};
}

Chart::Range Chart::data_y_range(const Range& x) const {
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (const auto& s : series_) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      const double v = s.y[i];
      if (!std::isfinite(v) || !std::isfinite(s.x[i]) || s.x[i] < x.low || s.x[i] > x.high)
        continue;
      if (log_y_ && v <= 0) continue;
      low = std::min(low, v);
      high = std::max(high, v);
    }
  }
  for (const auto& h : histograms_) {
    low = std::min(low, 0.0);
    for (double c : h.counts) high = std::max(high, c);
  }
  if (low > high) return log_y_ ? Range{0.1, 10} : Range{0, 1};
  return {low, high};
}

int Chart::legend_width() const {
  int widest = 0;
  for (const auto& s : series_) {
    if (!s.label.empty()) widest = std::max(widest, text_size(s.label, kSmallText).width);
  }
  for (const auto& b : bands_) {
    if (!b.label.empty()) widest = std::max(widest, text_size(b.label, kSmallText).width);
  }
  for (const auto& h : histograms_) {
    if (!h.label.empty()) widest = std::max(widest, text_size(h.label, kSmallText).width);
  }
  return widest == 0 ? 16 : widest + kSwatch + 28;
}

Chart::Layout Chart::layout(const cv::Rect& area, int left_margin, int right_margin) const {
  Layout l;
  Axes& axes = l.axes;
  axes.log_y = log_y_;
  axes.y_down = y_down_;

  // Vertical layout first: the plot height fixes the y ticks, whose labels fix the left margin.
  const int top = area.y + (title_.empty() && notes_.empty() ? 10 : 28);
  const int tick_row = 18;
  const int bottom_margin =
      (bands_.empty() ? 4 : kStripHeight + 4) + tick_row + (x_label_.empty() ? 4 : 22) + 4;
  const int plot_height = std::max(20, area.y + area.height - bottom_margin - top);

  const Range x = x_range_ ? *x_range_ : data_x_range();
  axes.x_min = x.low;
  axes.x_max = x.high > x.low ? x.high : x.low + 1;
  Range y = y_range_ ? *y_range_ : data_y_range({axes.x_min, axes.x_max});

  if (log_y_) {
    y.low = std::max(y.low, 1e-12);
    y.high = std::max(y.high, y.low * 10);
    axes.y_min = std::pow(10.0, std::floor(std::log10(y.low) + 1e-9));
    axes.y_max = std::pow(10.0, std::ceil(std::log10(y.high) - 1e-9));
    if (axes.y_max <= axes.y_min) axes.y_max = axes.y_min * 10;
    l.y_ticks = log_ticks(axes.y_min, axes.y_max);
    for (double v : l.y_ticks) l.y_labels.push_back(log_tick_label(v));
  } else {
    if (!y_range_) {
      const double pad = (y.high - y.low) * 0.03;
      // Data that is never negative (errors, counts) keeps its axis at zero.
      y.low = y.low >= 0 ? std::max(0.0, y.low - pad) : y.low - pad;
      y.high += pad;
    }
    const Ticks t = nice_ticks(y.low, y.high, std::max(3, plot_height / 45), !y_range_);
    axes.y_min = y_range_ ? y.low : t.values.front();
    axes.y_max = y_range_ ? y.high : t.values.back();
    if (axes.y_max <= axes.y_min) axes.y_max = axes.y_min + 1;
    l.y_ticks = t.values;
    for (double v : l.y_ticks) l.y_labels.push_back(tick_label(v, t.decimals));
  }
  int label_width = 0;
  for (const auto& lb : l.y_labels)
    label_width = std::max(label_width, text_size(lb, kSmallText).width);
  const int left = area.x + std::max(left_margin, (y_label_.empty() ? 6 : 26) + label_width + 8);
  const int right = area.x + area.width - std::max(right_margin, 12);
  axes.plot = cv::Rect(left, top, std::max(20, right - left), plot_height);
  return l;
}

int Chart::left_margin(const cv::Rect& area) const {
  return layout(area, 0, 0).axes.plot.x - area.x;
}

namespace {

int clamp_px(double v, int low, int high) {
  return std::clamp(static_cast<int>(std::lround(v)), low, high);
}

}  // namespace

Axes Chart::draw(cv::Mat& canvas, const cv::Rect& area, int left_margin, int right_margin) const {
  const Layout l = layout(area, left_margin, right_margin);
  const Ticks x_ticks =
      nice_ticks(l.axes.x_min, l.axes.x_max, std::max(4, l.axes.plot.width / 90), false);
  draw_background(canvas, l, x_ticks);
  draw_data(canvas, l.axes);
  const int below_axis = draw_frame(canvas, l, x_ticks);
  draw_markers(canvas, l.axes);
  draw_labels(canvas, area, l.axes, below_axis);
  draw_legend(canvas, area, l.axes);
  return l.axes;
}

// Tinted bands, then the grid.
void Chart::draw_background(cv::Mat& canvas, const Layout& l, const Ticks& x_ticks) const {
  const Axes& axes = l.axes;
  const cv::Rect& p = axes.plot;
  for (const auto& b : bands_) {
    if (!b.tint) continue;
    const int x0 = clamp_px(axes.to_px_x(b.x0), p.x, p.x + p.width);
    const int x1 = clamp_px(axes.to_px_x(b.x1), p.x, p.x + p.width);
    if (x1 > x0) {
      cv::rectangle(canvas, cv::Rect(x0, p.y, x1 - x0, p.height), lighter(b.color, 0.18),
                    cv::FILLED);
    }
  }
  for (double v : l.y_ticks) {
    const int py = static_cast<int>(std::lround(axes.to_px_y(v)));
    cv::line(canvas, {p.x, py}, {p.x + p.width - 1, py}, kGrid, 1);
  }
  for (double v : x_ticks.values) {
    const int px = static_cast<int>(std::lround(axes.to_px_x(v)));
    cv::line(canvas, {px, p.y}, {px, p.y + p.height - 1}, kGrid, 1);
  }
}

// Histograms and series, drawn into the plot area alone so that OpenCV clips them there.
void Chart::draw_data(cv::Mat& canvas, const Axes& axes) const {
  const cv::Rect& p = axes.plot;
  cv::Mat plot_area = canvas(p);
  auto local = [&](double dx, double dy) {
    const double y_value = log_y_ ? (dy > 0 ? dy : std::numeric_limits<double>::quiet_NaN()) : dy;
    return std::pair{axes.to_px_x(dx) - p.x, axes.to_px_y(y_value) - p.y};
  };
  for (const auto& h : histograms_) {
    for (std::size_t i = 0; i + 1 < h.edges.size() && i < h.counts.size(); ++i) {
      if (h.counts[i] <= 0) continue;
      const auto [x0, y0] = local(h.edges[i], h.counts[i]);
      const auto [x1, y1] = local(h.edges[i + 1], log_y_ ? axes.y_min : 0.0);
      const cv::Rect bar(
          cv::Point(static_cast<int>(std::lround(x0)), static_cast<int>(std::lround(y0))),
          cv::Point(static_cast<int>(std::lround(x1)), static_cast<int>(std::lround(y1))));
      cv::rectangle(plot_area, bar, lighter(h.color, 0.75), cv::FILLED);
      cv::rectangle(plot_area, bar, h.color, 1);
    }
  }
  for (const auto& s : series_) {
    std::vector<cv::Point> run;
    auto flush = [&] {
      if (run.size() == 1 && s.style == Style::kLine) {
        cv::circle(plot_area, run[0], s.thickness << kShift, s.color, cv::FILLED, cv::LINE_AA,
                   kShift);
      } else if (run.size() > 1 && s.style != Style::kMarkers) {
        cv::polylines(plot_area, run, false, s.color, s.thickness, cv::LINE_AA, kShift);
      }
      run.clear();
    };
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      const auto [px, py] = local(s.x[i], s.y[i]);
      if (!std::isfinite(px) || !std::isfinite(py)) {
        flush();
        continue;
      }
      run.push_back(fixed(px, py));
      if (s.style != Style::kLine) {
        cv::circle(plot_area, run.back(), s.marker_radius << kShift, s.color, cv::FILLED,
                   cv::LINE_AA, kShift);
      }
    }
    flush();
  }
}

// Frame, ticks, tick labels and the band strip; returns the baseline of the x tick labels.
int Chart::draw_frame(cv::Mat& canvas, const Layout& l, const Ticks& x_ticks) const {
  const Axes& axes = l.axes;
  const cv::Rect& p = axes.plot;
  const std::vector<double>& y_ticks = l.y_ticks;
  const std::vector<std::string>& y_labels = l.y_labels;
  cv::rectangle(canvas, p, kBlack, 1);
  for (std::size_t i = 0; i < y_ticks.size(); ++i) {
    const int py = static_cast<int>(std::lround(axes.to_px_y(y_ticks[i])));
    cv::line(canvas, {p.x - 4, py}, {p.x, py}, kBlack, 1);
    const cv::Size s = text_size(y_labels[i], kSmallText);
    put_text(canvas, y_labels[i], {p.x - 7 - s.width, py + s.height / 2}, kSmallText);
  }
  const int strip_top = p.y + p.height + 2;
  const int tick_label_base = strip_top + (bands_.empty() ? 0 : kStripHeight + 2) + 14;
  for (double v : x_ticks.values) {
    const int px = static_cast<int>(std::lround(axes.to_px_x(v)));
    cv::line(canvas, {px, p.y + p.height}, {px, p.y + p.height + 3}, kBlack, 1);
    const std::string l = tick_label(v, x_ticks.decimals);
    const cv::Size s = text_size(l, kSmallText);
    put_text(canvas, l, {px - s.width / 2, tick_label_base}, kSmallText);
  }

  for (const auto& b : bands_) {
    const int x0 = clamp_px(axes.to_px_x(b.x0), p.x, p.x + p.width);
    const int x1 = clamp_px(axes.to_px_x(b.x1), p.x, p.x + p.width);
    if (x1 >= x0) {
      cv::rectangle(canvas, cv::Rect(x0, strip_top + 1, std::max(1, x1 - x0), kStripHeight),
                    b.color, cv::FILLED);
    }
  }
  return tick_label_base;
}

// Dashed lines, labels staggered over three rows so that close events stay legible.
void Chart::draw_markers(cv::Mat& canvas, const Axes& axes) const {
  const cv::Rect& p = axes.plot;
  std::vector<int> row_end(3, std::numeric_limits<int>::min());
  for (const auto& m : markers_) {
    if (m.x < axes.x_min || m.x > axes.x_max) continue;
    const int px = static_cast<int>(std::lround(axes.to_px_x(m.x)));
    dashed_vertical(canvas, px, p.y + 1, p.y + p.height - 1, m.color);
    if (m.label.empty()) continue;
    const cv::Size s = text_size(m.label, kSmallText);
    int x0 = px + 3;
    if (x0 + s.width > p.x + p.width - 2) x0 = px - 3 - s.width;
    for (std::size_t row = 0; row < row_end.size(); ++row) {
      if (x0 <= row_end[row] + 4) continue;
      put_label(canvas, m.label, {x0, p.y + 14 + static_cast<int>(row) * 16}, m.color);
      row_end[row] = x0 + s.width;
      break;
    }
  }
}

// Title with notes, axis labels.
void Chart::draw_labels(cv::Mat& canvas, const cv::Rect& area, const Axes& axes,
                        int below_axis) const {
  const cv::Rect& p = axes.plot;
  const int tick_label_base = below_axis;
  if (!title_.empty() || !notes_.empty()) {
    put_text(canvas, title_, {p.x, area.y + 19}, kTitleText);
    std::string joined;
    for (const auto& n : notes_) joined += (joined.empty() ? "" : "   ") + n;
    const int after = p.x + (title_.empty() ? 0 : text_size(title_, kTitleText).width + 16);
    put_text(canvas, joined, {after, area.y + 19}, kSmallText + 0.03, kNoteColour);
  }
  if (!x_label_.empty()) {
    const cv::Size s = text_size(x_label_, kSmallText + 0.05);
    put_text(canvas, x_label_, {p.x + (p.width - s.width) / 2, tick_label_base + 20},
             kSmallText + 0.05);
  }
  if (!y_label_.empty()) put_vertical_text(canvas, y_label_, {area.x + 13, p.y + p.height / 2});
}

// Legend right of the plot area: series, then one entry per band label, then histograms.
void Chart::draw_legend(cv::Mat& canvas, const cv::Rect& area, const Axes& axes) const {
  const cv::Rect& p = axes.plot;
  std::vector<LegendEntry> entries;
  for (const auto& s : series_) {
    if (!s.label.empty())
      entries.push_back({s.label, s.color,
                         s.style == Style::kMarkers ? LegendEntry::kMarker : LegendEntry::kLine});
  }
  std::map<std::string, bool> seen;
  for (const auto& b : bands_) {
    if (b.label.empty() || seen[b.label]) continue;
    seen[b.label] = true;
    entries.push_back({b.label, b.color, LegendEntry::kBox});
  }
  for (const auto& h : histograms_) {
    if (!h.label.empty()) entries.push_back({h.label, h.color, LegendEntry::kBox});
  }
  const int lx = p.x + p.width + 12;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const int cy = p.y + 8 + static_cast<int>(i) * kLegendRow;
    if (cy > area.y + area.height - 4) break;
    const auto& e = entries[i];
    switch (e.kind) {
      case LegendEntry::kLine:
        cv::line(canvas, {lx, cy}, {lx + kSwatch, cy}, e.colour, 2, cv::LINE_AA);
        break;
      case LegendEntry::kMarker:
        cv::circle(canvas, {lx + kSwatch / 2, cy}, 4, e.colour, cv::FILLED, cv::LINE_AA);
        break;
      case LegendEntry::kBox:
        cv::rectangle(canvas, cv::Rect(lx, cy - 5, kSwatch, 10), e.colour, cv::FILLED);
        break;
    }
    put_text(canvas, e.label, {lx + kSwatch + 6, cy + 5}, kSmallText);
  }
}

}  // namespace vigor::plot_tool
