// End-to-end latency from the image to the velocity screw: VelocityScrew.header.stamp_ns (when
// the servo sent it) - VelocityScrew.source_image_stamp_ns (the stamp of the image the tracked
// pose came from, i.e. the exposure mapped to host time). Both are host-clock stamps set by the
// components, so the figure does not depend on the recorder's own delay. For the breakdown, the
// pose's arrival at the recorder (log time - TrackedPose stamp) is drawn beside it.
#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "plot_common.hpp"
#include "vigor/plot_tool/plots.hpp"

namespace vigor::plot_tool {

std::vector<LatencySample> screw_latencies(const Recording& r) {
  std::vector<LatencySample> out;
  std::set<std::int64_t> seen;  // source image stamps already answered
  for (const auto& s : r.screws) {
    if (s.source_image_stamp_ns == 0 || s.stamp_ns == 0) continue;  // idle zero: no image
    if (!seen.insert(s.source_image_stamp_ns).second) continue;     // a repeat of that command
    out.push_back({s.t, static_cast<double>(s.stamp_ns - s.source_image_stamp_ns) * 1e-6});
  }
  return out;
}

double percentile(std::vector<double> values, double fraction) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double rank = std::clamp(fraction, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(rank));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (rank - static_cast<double>(below)) * (values[above] - values[below]);
}

PlotResult plot_latency(const Recording& r, const PlotOptions& options) {
  PlotResult result{"latency", {}, {}, {}};
  const detail::Window w = detail::time_window(r, options);
  std::vector<LatencySample> all = screw_latencies(r);
  std::vector<LatencySample> samples;
  std::copy_if(all.begin(), all.end(), std::back_inserter(samples),
               [&](const LatencySample& s) { return s.t >= w.from && s.t <= w.to; });
  if (samples.empty()) {
    result.summary =
        r.screws.empty()
            ? "skipped: " + missing_topic(r, options.topics.screw, "vigor::msg::VelocityScrew")
            : "skipped: no screw of topic " + options.topics.screw +
                  " derives from an image (source_image_stamp_ns is 0 in all)";
    return result;
  }
  std::vector<double> ms;
  for (const auto& s : samples) ms.push_back(s.ms);
  const double p50 = percentile(ms, 0.5);
  const double p99 = percentile(ms, 0.99);
  const auto [low_it, high_it] = std::minmax_element(ms.begin(), ms.end());
  const double low = *low_it, high = *high_it;

  // Pose arrival at the recorder, for the breakdown.
  Series pose_arrival{"image -> pose at the recorder", {}, {}, palette(1), Style::kMarkers};
  pose_arrival.marker_radius = 2;
  for (const auto& p : r.poses) {
    if (p.stamp_ns == 0) continue;
    const double log_ns = static_cast<double>(r.start_ns) + p.t * 1e9;
    pose_arrival.x.push_back(p.t);
    pose_arrival.y.push_back((log_ns - static_cast<double>(p.stamp_ns)) * 1e-6);
  }

  Figure figure({1400, 650},
                "Latency image -> velocity screw (" + options.topics.screw +
                    "): " + r.file.filename().string(),
                1, 3);
  Chart& histogram = figure.panel(0, 0);
  const std::size_t bins = std::clamp<std::size_t>(ms.size() / 10, 10, 60);
  const double span = std::max(high - low, 1e-3);
  Histogram h{{}, std::vector<double>(bins, 0.0), "", palette(0)};
  for (std::size_t i = 0; i <= bins; ++i)
    h.edges.push_back(low + span * static_cast<double>(i) / bins);
  for (double v : ms) {
    const auto bin = std::min(bins - 1, static_cast<std::size_t>((v - low) / span * bins));
    h.counts[bin] += 1;
  }
  histogram.title("Histogram")
      .note(fmt::format("{} commands", ms.size()))
      .x_label("image stamp -> screw stamp (ms)")
      .y_label("commands")
      .add(std::move(h))
      .add(Marker{p50, fmt::format("p50 {:.1f} ms", p50), palette(3)})
      .add(Marker{p99, fmt::format("p99 {:.1f} ms", p99), palette(3)});
  histogram.x_range(low - span * 0.02, high + span * 0.02);

  Chart& over_time = figure.panel(0, 1, 1, 2);
  Series screw{"image -> screw", {}, {}, palette(0), Style::kMarkers};
  screw.marker_radius = 2;
  for (const auto& s : samples) {
    screw.x.push_back(s.t);
    screw.y.push_back(s.ms);
  }
  over_time.title("Over time")
      .x_label("time since the start of the recording (s)")
      .y_label("ms")
      .x_range(w.from, w.to)
      .note(fmt::format("p50 {:.1f} ms, p99 {:.1f} ms", p50, p99))
      .add(std::move(pose_arrival))
      .add(std::move(screw));  // on top: the figure's subject
  detail::add_robot_status(over_time, r);

  result.file = detail::output_file(options, result.name);
  figure.save(result.file);
  result.axes = figure.axes();
  result.summary = fmt::format(
      "{} commands from distinct images ({} repeats and idle screws left out); image -> screw "
      "p50 {:.1f} ms, p99 {:.1f} ms, min {:.1f} ms, max {:.1f} ms",
      samples.size(), r.screws.size() - all.size(), p50, p99, low, high);
  return result;
}

}  // namespace vigor::plot_tool
