#include "vigor/plot_tool/plot_cli.hpp"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <set>
#include <vigor/pose_servo/taught_target.hpp>

#include "vigor/plot_tool/plots.hpp"

namespace vigor::plot_tool {

namespace {

namespace fs = std::filesystem;

// The pose servo of the demo keeps its taught target beside the recording (VIGOR_RUN_DIR).
constexpr const char* kTargetBesideRecording = "pose_servo_target.yaml";

const std::set<std::string> kFigureNames = {"fig7", "fig8", "tracker", "latency"};

bool wanted(const std::set<std::string>& only, const std::string& result_name) {
  if (only.empty()) return true;
  for (const auto& name : only) {
    if (result_name.rfind(name, 0) == 0) return true;
  }
  return false;
}

}  // namespace

int run_plot_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err) {
  CLI::App app(
      "Draw a recording (vigor record) as PNG figures: the paper's Fig. 7 (joint and Cartesian "
      "convergence, with the robot mode and its stops on the time axis), Fig. 8 (image-space "
      "convergence of each point, from ImagePoints topics), the tracker's residual and inliers, "
      "and the latency from image stamp to velocity screw. Prints one line per figure.",
      "vigor plot");
  std::string file;
  std::string out_dir;
  std::string target_file;
  std::vector<std::string> only;
  PlotOptions options;
  double from_s = -1, to_s = -1;
  app.add_option("FILE", file, "MCAP recording made by vigor record")->required();
  app.add_option("-o,--out", out_dir,
                 "Folder for the PNG files (default: FILE's stem + \"-plots\")");
  app.add_option("--from", from_s, "Start of the time window, s since the recording's start")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--to", to_s, "End of the time window, s since the recording's start")
      ->check(CLI::NonNegativeNumber);
  app.add_option(
      "--target", target_file,
      "The pose servo's taught target (YAML); the Cartesian error is measured against it. "
      "Default: pose_servo_target.yaml beside FILE if there is one, else the last "
      "tracked pose");
  app.add_flag("--log-error", options.log_error, "Logarithmic axes for the errors");
  app.add_option("--only", only, "Draw only these figures")
      ->check(CLI::IsMember(kFigureNames))
      ->delimiter(',');
  app.add_option("--joint-topic", options.topics.joint_state, "JointState topic")
      ->capture_default_str();
  app.add_option("--status-topic", options.topics.status, "RobotStatus topic")
      ->capture_default_str();
  app.add_option("--pose-topic", options.topics.pose, "TrackedPose topic")->capture_default_str();
  app.add_option("--screw-topic", options.topics.screw, "VelocityScrew topic")
      ->capture_default_str();
  app.add_option("--health-topic", options.topics.health, "Health topic")->capture_default_str();
  app.add_option("--goal-marker", options.topics.goal_marker,
                 "An ImagePoints topic whose name contains this holds goal points s*")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e, out, err) == 0 ? 0 : 2;  // --help is a "parse error" that succeeds
  }
  if (from_s >= 0) options.from_s = from_s;
  if (to_s >= 0) options.to_s = to_s;
  if (options.from_s && options.to_s && *options.to_s <= *options.from_s) {
    err << "vigor_plot: error: --to (" << to_s << ") must be after --from (" << from_s << ")\n";
    return 2;
  }

  try {
    const fs::path recording_file(file);
    if (!target_file.empty()) {
      const auto target = pose_servo::load_target(target_file);  // throws naming the file and key
      if (!target) {
        err << "vigor_plot: error: " << target_file << ": no such file\n";
        return 1;
      }
      options.target = target->camera_from_object;
      options.target_origin = fs::path(target_file).filename().string();
    } else if (const fs::path beside = recording_file.parent_path() / kTargetBesideRecording;
               fs::exists(beside)) {
      try {  // found, not asked for: a broken file must not stop the figures
        options.target = pose_servo::load_target(beside.string())->camera_from_object;
        options.target_origin = beside.filename().string();
      } catch (const std::exception& e) {
        err << "vigor_plot: warning: " << e.what() << "; errors against the last tracked pose\n";
      }
    }
    options.out_dir =
        out_dir.empty() ? recording_file.parent_path() / (recording_file.stem().string() + "-plots")
                        : fs::path(out_dir);

    const Recording recording = read_recording(recording_file, options.topics);
    for (const auto& problem : recording.problems)
      err << "vigor_plot: warning: " << problem << "\n";
    if (options.from_s && *options.from_s >= recording.duration_s) {
      err << "vigor_plot: error: --from " << *options.from_s << " s is past the end of " << file
          << " (" << recording.duration_s << " s)\n";
      return 2;
    }
    std::set<std::string> only_set(only.begin(), only.end());
    std::vector<PlotResult> results;
    if (wanted(only_set, "fig7")) results.push_back(plot_convergence(recording, options));
    if (wanted(only_set, "fig8")) {
      for (auto& r : plot_image_points(recording, options)) results.push_back(std::move(r));
    }
    if (wanted(only_set, "tracker")) results.push_back(plot_tracker(recording, options));
    if (wanted(only_set, "latency")) results.push_back(plot_latency(recording, options));

    int written = 0;
    for (const auto& r : results) {
      if (r.written()) {
        out << r.file.string() << ": " << r.summary << "\n";
        ++written;
      } else {
        out << r.name << ": " << r.summary << "\n";
      }
    }
    if (written == 0) {
      err << "vigor_plot: nothing to plot in " << file << "\n";
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    err << "vigor_plot: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace vigor::plot_tool
