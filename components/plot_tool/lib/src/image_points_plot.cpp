// Paper Fig. 8: "2D convergence for each of the image points". For each camera's observed
// ImagePoints stream: the path of every point in the image (start, goal) and its distance to
// the goal s* over time. The goal is the latest sample of a goal stream of the same camera at or
// before each observation (the goal moves when the goal transfer updates it); without a goal
// stream, the point's last observed position.
#include <spdlog/fmt/fmt.h>

#include <cctype>
#include <cmath>
#include <map>

#include "plot_common.hpp"
#include "vigor/plot_tool/plots.hpp"

namespace vigor::plot_tool {

namespace {

using PointMap = std::map<std::uint32_t, cv::Point2d>;

PointMap by_id(const PointsSample& s) {
  PointMap m;
  for (const auto& p : s.points) m[p.id] = {p.u, p.v};
  return m;
}

const PointsStream* goal_stream_for(const Recording& r, const PointsStream& observed) {
  for (const auto& s : r.points) {
    if (s.goal && s.camera_id == observed.camera_id) return &s;
  }
  return nullptr;
}

// Each point's last position in the stream.
PointMap last_positions(const PointsStream& s) {
  PointMap last;
  for (const auto& sample : s.samples) {
    for (const auto& p : sample.points) last[p.id] = {p.u, p.v};
  }
  return last;
}

std::string file_safe(const std::string& text) {
  std::string out;
  for (char c : text) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out.empty() ? "camera" : out;
}

PlotResult plot_stream(const Recording& r, const PointsStream& observed,
                       const PlotOptions& options) {
  const std::string camera = observed.camera_id.empty() ? observed.topic : observed.camera_id;
  PlotResult result{"fig8_points_" + file_safe(camera), {}, {}, {}};
  const detail::Window w = detail::time_window(r, options);
  const PointsStream* goal = goal_stream_for(r, observed);
  const PointMap fallback_goal = last_positions(observed);

  Figure figure({1400, 700},
                fmt::format("Image-space convergence (paper Fig. 8): {}, camera {}",
                            r.file.filename().string(), camera),
                1, 2);
  Chart& image = figure.panel(0, 0);
  image.title("Image points: path from start (o) to goal (x)")
      .x_label("u (px)")
      .y_label("v (px)")
      .y_down();
  const auto size = r.image_sizes.find(observed.camera_id);
  if (size != r.image_sizes.end()) {
    image.x_range(0, size->second[0]).y_range(0, size->second[1]);
  }
  Chart& error = figure.panel(0, 1);
  error.title(goal ? "Distance to the goal |s - s*|" : "Distance to the last observed position")
      .y_label("px")
      .x_label("time since the start of the recording (s)")
      .x_range(w.from, w.to)
      .log_y(options.log_error);

  std::map<std::uint32_t, Series> paths, errors;
  std::map<std::uint32_t, std::pair<double, double>> first_last_error;
  std::size_t next_goal = 0;
  PointMap current_goal;
  for (const auto& sample : observed.samples) {
    if (sample.t < w.from || sample.t > w.to) continue;
    if (goal) {
      while (next_goal < goal->samples.size() && goal->samples[next_goal].t <= sample.t) {
        current_goal = by_id(goal->samples[next_goal++]);
      }
    }
    const PointMap& s_star = goal ? current_goal : fallback_goal;
    for (const auto& p : sample.points) {
      Series& path = paths[p.id];
      path.x.push_back(p.u);
      path.y.push_back(p.v);
      const auto g = s_star.find(p.id);
      if (g == s_star.end()) continue;
      const double d = std::hypot(p.u - g->second.x, p.v - g->second.y);
      errors[p.id].x.push_back(sample.t);
      errors[p.id].y.push_back(d);
      auto& fl = first_last_error.try_emplace(p.id, d, d).first->second;
      fl.second = d;
    }
  }
  if (paths.empty()) {
    result.summary = "skipped: topic " + observed.topic + " has no valid points in the time window";
    return result;
  }
  Series starts{"start", {}, {}, kGrey, Style::kMarkers};
  starts.marker_radius = 5;
  Series goals{
      goal ? "goal s* (" + goal->topic + ")" : "last position", {}, {}, kBlack, Style::kMarkers};
  goals.marker_radius = 3;
  std::size_t index = 0;
  for (auto& [id, path] : paths) {
    path.label = "point " + std::to_string(id);
    path.color = palette(index);
    path.thickness = 1;
    starts.x.push_back(path.x.front());
    starts.y.push_back(path.y.front());
    const PointMap& s_star = goal ? current_goal : fallback_goal;
    if (const auto g = s_star.find(id); g != s_star.end()) {
      goals.x.push_back(g->second.x);
      goals.y.push_back(g->second.y);
    }
    image.add(std::move(path));
    if (auto e = errors.find(id); e != errors.end()) {
      e->second.label = "point " + std::to_string(id);
      e->second.color = palette(index);
      error.add(std::move(e->second));
    }
    ++index;
  }
  image.add(std::move(starts));
  image.add(std::move(goals));
  detail::add_robot_status(error, r);

  double worst_first = 0, worst_last = 0;
  for (const auto& [id, fl] : first_last_error) {
    worst_first = std::max(worst_first, fl.first);
    worst_last = std::max(worst_last, fl.second);
  }
  result.file = detail::output_file(options, result.name);
  figure.save(result.file);
  result.axes = figure.axes();
  result.summary = fmt::format(
      "{} ({}), {} samples of {} points; largest distance to {} {:.1f} -> {:.2f} px",
      observed.topic, camera, observed.samples.size(), paths.size(),
      goal ? "the goal (" + goal->topic + ")" : "the last position", worst_first, worst_last);
  return result;
}

}  // namespace

std::vector<PlotResult> plot_image_points(const Recording& r, const PlotOptions& options) {
  std::vector<PlotResult> results;
  for (const auto& stream : r.points) {
    if (!stream.goal) results.push_back(plot_stream(r, stream, options));
  }
  if (results.empty()) {
    PlotResult skipped{"fig8_points", {}, {}, {}};
    skipped.summary = r.points.empty()
                          ? "skipped: no topic of type vigor::msg::ImagePoints in the recording "
                            "(the fixed-camera servo publishes them)"
                          : "skipped: only goal ImagePoints topics, no observed points";
    results.push_back(std::move(skipped));
  }
  return results;
}

}  // namespace vigor::plot_tool
