// The edge tracker over the run (tracker/pose, TrackedPose): robust RMS residual of the normal
// distances (px), tracking nodes sampled and matched (inliers), inlier ratio and quality, with
// the tracking state as a band and each state change marked.
#include <spdlog/fmt/fmt.h>

#include <limits>

#include "plot_common.hpp"
#include "vigor/plot_tool/plots.hpp"

namespace vigor::plot_tool {

PlotResult plot_tracker(const Recording& r, const PlotOptions& options) {
  PlotResult result{"tracker", {}, {}, {}};
  if (r.poses.empty()) {
    result.summary = "skipped: " + missing_topic(r, options.topics.pose, "vigor::msg::TrackedPose");
    return result;
  }
  const detail::Window w = detail::time_window(r, options);
  Figure figure({1400, 1050},
                "Edge tracker (" + options.topics.pose + "): " + r.file.filename().string(), 3, 1);
  Series residual{"residual (robust RMS)", {}, {}, palette(0)};
  Series sampled{"nodes sampled", {}, {}, palette(7)};
  Series matched{"nodes matched (inliers)", {}, {}, palette(2)};
  Series ratio{"inlier ratio", {}, {}, palette(2)};
  Series quality{"quality", {}, {}, palette(1)};
  std::vector<double> residuals, inliers;
  std::size_t changes = 0, ok = 0;
  for (std::size_t i = 0; i < r.poses.size(); ++i) {
    const PoseSample& p = r.poses[i];
    if (i > 0 && p.state != r.poses[i - 1].state) ++changes;
    residual.x.push_back(p.t);
    residual.y.push_back(p.residual_px);
    sampled.x.push_back(p.t);
    sampled.y.push_back(p.nodes_sampled);
    matched.x.push_back(p.t);
    matched.y.push_back(p.nodes_matched);
    ratio.x.push_back(p.t);
    ratio.y.push_back(p.nodes_sampled > 0 ? static_cast<double>(p.nodes_matched) / p.nodes_sampled
                                          : std::numeric_limits<double>::quiet_NaN());
    quality.x.push_back(p.t);
    quality.y.push_back(p.quality);
    if (p.t < w.from || p.t > w.to || p.state != TrackingState::kOk) continue;
    ++ok;
    residuals.push_back(p.residual_px);
    inliers.push_back(p.nodes_matched);
  }
  const bool few_changes = changes <= 20;  // past that, labels would only cover each other
  Chart& res = figure.panel(0, 0);
  res.title("Residual").y_label("px").x_range(w.from, w.to).add(std::move(residual));
  detail::add_tracking_state(res, r, few_changes);
  Chart& nodes = figure.panel(1, 0);
  nodes.title("Tracking nodes").y_label("nodes").x_range(w.from, w.to);
  nodes.add(std::move(sampled)).add(std::move(matched));
  detail::add_tracking_state(nodes, r, false);
  Chart& fractions = figure.panel(2, 0);
  fractions.title("Inlier ratio and quality")
      .y_label("0..1")
      .x_range(w.from, w.to)
      .y_range(0, 1.05)
      .x_label("time since the start of the recording (s)");
  fractions.add(std::move(ratio)).add(std::move(quality));
  detail::add_tracking_state(fractions, r, false);
  if (!residuals.empty()) {
    res.note(fmt::format("TRACKING_OK: p50 {:.2f} px, p99 {:.2f} px", percentile(residuals, 0.5),
                         percentile(residuals, 0.99)));
  }

  result.file = detail::output_file(options, result.name);
  figure.save(result.file);
  result.axes = figure.axes();
  result.summary = fmt::format("{} poses, {} TRACKING_OK in the window", r.poses.size(), ok);
  if (!residuals.empty()) {
    result.summary += fmt::format("; residual p50 {:.2f} px, p99 {:.2f} px; inliers p50 {:.0f}",
                                  percentile(residuals, 0.5), percentile(residuals, 0.99),
                                  percentile(inliers, 0.5));
  }
  result.summary += fmt::format("; {} tracking state change(s)", changes);
  std::size_t listed = 0;
  for (std::size_t i = 1; i < r.poses.size() && listed < 3; ++i) {
    if (r.poses[i].state == r.poses[i - 1].state) continue;
    result.summary += fmt::format("{} {} at {:.2f} s", listed == 0 ? ":" : ",",
                                  detail::tracking_state_name(r.poses[i].state), r.poses[i].t);
    ++listed;
  }
  return result;
}

}  // namespace vigor::plot_tool
