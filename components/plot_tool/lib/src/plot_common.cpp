#include "plot_common.hpp"

#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <iterator>

#include "vigor/runtime/robot_mode.hpp"

namespace vigor::plot_tool::detail {

namespace {

// vigor::msg::RobotMode, in enumerator order (as runtime::kRobotModeNames).
const Color kModeColours[] = {
    {150, 150, 150},  // DISCONNECTED
    {205, 185, 160},  // DISARMED: grey-blue
    {60, 170, 60},    // ARMED: green
    {0, 140, 255},    // STOPPING: orange
    {180, 90, 160},   // JOGGING: purple
    {200, 120, 30},   // MOVING: blue
    {40, 40, 220},    // FAULT: red
};
static_assert(std::size(kModeColours) == runtime::kRobotModeNames.size());
constexpr int kModeStopping = 3;
constexpr int kModeFault = 6;

bool is_stop(int mode) { return mode == kModeStopping || mode == kModeFault; }

Color mode_colour(int mode) {
  return mode >= 0 && mode < static_cast<int>(std::size(kModeColours)) ? kModeColours[mode] : kGrey;
}

}  // namespace

Window time_window(const Recording& recording, const PlotOptions& options) {
  Window w{options.from_s.value_or(0.0), options.to_s.value_or(recording.duration_s)};
  if (w.to <= w.from) w.to = w.from + 1.0;
  return w;
}

std::vector<StopEvent> stop_events(const Recording& recording) {
  std::vector<StopEvent> events;
  int previous = -1;
  for (const auto& s : recording.statuses) {
    if (is_stop(s.mode) && !is_stop(previous)) {
      events.push_back({s.t, runtime::robot_mode_name(s.mode), s.stop_reason});
    } else if (is_stop(s.mode) && !events.empty() && events.back().reason.empty()) {
      events.back().reason = s.stop_reason;  // the reason may come a cycle after the mode
    }
    previous = s.mode;
  }
  return events;
}

void add_robot_status(Chart& chart, const Recording& recording) {
  const auto& statuses = recording.statuses;
  for (std::size_t i = 0; i < statuses.size();) {
    std::size_t j = i;
    while (j + 1 < statuses.size() && statuses[j + 1].mode == statuses[i].mode) ++j;
    const double end = j + 1 < statuses.size() ? statuses[j + 1].t : statuses[j].t;
    chart.add(Band{statuses[i].t, end, "robot " + runtime::robot_mode_name(statuses[i].mode),
                   mode_colour(statuses[i].mode), is_stop(statuses[i].mode)});
    i = j + 1;
  }
  for (const auto& e : stop_events(recording)) {
    chart.add(Marker{e.t, shorten(e.mode + (e.reason.empty() ? "" : ": " + e.reason), 60),
                     mode_colour(kModeFault)});
  }
}

std::string describe_stops(const Recording& recording) {
  const auto events = stop_events(recording);
  if (events.empty()) return recording.statuses.empty() ? "" : "; no robot stop";
  std::string text = fmt::format("; {} robot stop(s):", events.size());
  for (std::size_t i = 0; i < events.size() && i < 3; ++i) {
    text += fmt::format(" {} at {:.2f} s{}", events[i].mode, events[i].t,
                        events[i].reason.empty() ? "" : " (" + events[i].reason + ")");
  }
  return text;
}

std::string tracking_state_name(TrackingState s) {
  switch (s) {
    case TrackingState::kOk:
      return "TRACKING_OK";
    case TrackingState::kLost:
      return "TRACKING_LOST";
    default:
      return "INITIALISING";
  }
}

void add_tracking_state(Chart& chart, const Recording& recording, bool label_markers) {
  const auto colour = [](TrackingState s) {
    return s == TrackingState::kOk     ? Color{60, 170, 60}
           : s == TrackingState::kLost ? Color{40, 40, 220}
                                       : Color{0, 200, 230};
  };
  const auto& poses = recording.poses;
  for (std::size_t i = 0; i < poses.size();) {
    std::size_t j = i;
    while (j + 1 < poses.size() && poses[j + 1].state == poses[i].state) ++j;
    const double end = j + 1 < poses.size() ? poses[j + 1].t : poses[j].t;
    chart.add(Band{poses[i].t, end, tracking_state_name(poses[i].state), colour(poses[i].state),
                   poses[i].state == TrackingState::kLost});
    if (i > 0) {
      const std::string reason = poses[i].reason.empty() ? "" : ": " + poses[i].reason;
      chart.add(
          Marker{poses[i].t,
                 label_markers ? shorten(tracking_state_name(poses[i].state) + reason, 50) : "",
                 colour(poses[i].state)});
    }
    i = j + 1;
  }
}

std::filesystem::path output_file(const PlotOptions& options, const std::string& name) {
  std::filesystem::create_directories(options.out_dir);
  return options.out_dir / (name + ".png");
}

std::string shorten(const std::string& text, std::size_t max) {
  if (text.size() <= max) return text;
  return text.substr(0, max > 3 ? max - 3 : 0) + "...";
}

}  // namespace vigor::plot_tool::detail
