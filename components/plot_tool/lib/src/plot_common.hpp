#pragma once
// Pieces the figures share: the time window, the robot-mode band with its stop markers, the
// tracking-state band, and the output file name.
#include <string>
#include <vector>

#include "vigor/plot_tool/chart.hpp"
#include "vigor/plot_tool/plots.hpp"

namespace vigor::plot_tool::detail {

struct Window {
  double from = 0, to = 1;
};
Window time_window(const Recording& recording, const PlotOptions& options);

// A controlled stop or a latched fault: when the robot entered STOPPING or FAULT, and why.
struct StopEvent {
  double t = 0;
  std::string mode;
  std::string reason;
};
std::vector<StopEvent> stop_events(const Recording& recording);
// The robot mode as a band under `chart` and each stop as a labelled marker.
void add_robot_status(Chart& chart, const Recording& recording);
// "; 1 stop: FAULT at 41.20 s (command deadline missed)" or "".
std::string describe_stops(const Recording& recording);

std::string tracking_state_name(TrackingState s);
void add_tracking_state(Chart& chart, const Recording& recording, bool label_markers);

// `name`.png in the output folder (created if missing).
std::filesystem::path output_file(const PlotOptions& options, const std::string& name);

// A label shortened to `max` characters with "...".
std::string shorten(const std::string& text, std::size_t max);

}  // namespace vigor::plot_tool::detail
