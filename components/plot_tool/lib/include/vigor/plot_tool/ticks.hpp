#pragma once
// Axis ticks at "nice" values (1, 2, 2.5, 5 times a power of ten), as chart libraries place
// them (after Heckbert, "Nice numbers for graph labels", Graphics Gems 1990), and their labels.
#include <string>
#include <vector>

namespace vigor::plot_tool {

struct Ticks {
  double first = 0;  // first tick, >= the range's low end (or its nice extension)
  double step = 1;
  std::vector<double> values;
  int decimals = 0;  // digits after the point that every label needs
};

// A nice number near `x` (> 0): rounded to the closest of 1, 2, 2.5, 5, 10 × 10^k when `round`,
// else the smallest of them that is >= x.
double nice_number(double x, bool round);

// About `target_count` ticks covering [low, high]. With `extend`, the range grows to the
// enclosing ticks (the axis then starts and ends on a tick); without it, only the ticks inside
// [low, high] are returned. low == high gets a range of its own around the value.
Ticks nice_ticks(double low, double high, int target_count, bool extend);

// Ticks at each power of ten in [low, high] (> 0) for a logarithmic axis; 1-2-5 steps inside a
// decade when the range spans fewer than three decades.
std::vector<double> log_ticks(double low, double high);

// "12.5", "0.05", "1e-04": `decimals` digits, exponent form for very small or large values.
std::string tick_label(double value, int decimals);

}  // namespace vigor::plot_tool
