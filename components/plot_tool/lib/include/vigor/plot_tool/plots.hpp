#pragma once
// The figures of `vigor plot`, each built from a decoded Recording and written as a PNG:
//   fig7_convergence.png   paper Fig. 7: joints relative to their final value (deg), Cartesian
//                          translation (mm) and rotation (deg) error, robot mode band and stops
//   fig8_points_<cam>.png  paper Fig. 8: image-space convergence of each point (ImagePoints)
//   tracker.png            residual, inliers, quality of tracker/pose; tracking state changes
//   latency.png            image stamp -> velocity screw: histogram and over time, p50/p99
// A figure with no data is skipped; its result says which topic was missing.
#include <Eigen/Geometry>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "vigor/plot_tool/chart.hpp"
#include "vigor/plot_tool/recording.hpp"

namespace vigor::plot_tool {

struct PlotOptions {
  std::filesystem::path out_dir = ".";
  TopicNames topics;
  // Time window, seconds from the recording's start (default: all of it).
  std::optional<double> from_s;
  std::optional<double> to_s;
  // The servo's taught target E_t (camera <- object): the Cartesian error is then that of
  // eq. 13-15 against it; without it, against the last tracked pose.
  std::optional<Eigen::Isometry3d> target;
  std::string target_origin;  // where the target came from, for the legend
  bool log_error = false;     // logarithmic error axes (Fig. 7 right, Fig. 8 right)
};

struct PlotResult {
  std::string name;            // "fig7_convergence", ...
  std::filesystem::path file;  // empty when skipped
  std::string summary;         // one line: what is drawn, or why it was skipped
  std::vector<Axes> axes;      // each panel's placement (tests, overlays)
  bool written() const { return !file.empty(); }
};

// Latency of each command that derives from a new image (the servo repeats its last screw
// between poses; the repeats are left out): screw header stamp - source image stamp.
struct LatencySample {
  double t = 0;  // s since the recording's start
  double ms = 0;
};
std::vector<LatencySample> screw_latencies(const Recording& recording);
// Linear interpolation between the closest ranks (as numpy's default); NaN if empty.
double percentile(std::vector<double> values, double fraction);

PlotResult plot_convergence(const Recording& recording, const PlotOptions& options);
std::vector<PlotResult> plot_image_points(const Recording& recording, const PlotOptions& options);
PlotResult plot_tracker(const Recording& recording, const PlotOptions& options);
PlotResult plot_latency(const Recording& recording, const PlotOptions& options);

}  // namespace vigor::plot_tool
