// `vigor track` (run as vigor_track): the edge tracker over a folder of recorded images, one CSV
// row per frame, optionally an overlay picture per frame. Exit codes: 0 done, 2 bad input.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <vigor/edge_tracker/bsp_visibility.hpp>
#include <vigor/edge_tracker/edge_tracker.hpp>
#include <vigor/edge_tracker/tracker_parameters.hpp>
#include <vigor/geometry/camera_model.hpp>
#include <vigor/runtime/parameters.hpp>
#include <vigor/scene/model.hpp>
#include <vigor/track_tool/image_folder.hpp>
#include <vigor/track_tool/overlay.hpp>
#include <vigor/track_tool/pose_argument.hpp>
#include <vigor/track_tool/pose_csv.hpp>

namespace fs = std::filesystem;
using namespace vigor;

namespace {

constexpr int kBadInput = 2;

struct Options {
  std::string model, camera, images, out, overlay, params_file, log_level = "warn";
  std::vector<std::string> init_pose, overrides;
  int progress_every = 50;
  double rate_hz = 25;
};

// Everything that is checked before the first frame: a problem here is bad input (exit 2).
struct Setup {
  edge_tracker::EdgeTrackerConfig config;
  std::shared_ptr<edge_tracker::BspVisibility> visibility;
  geometry::CameraModel camera{geometry::CameraIntrinsics{}};
  Eigen::Isometry3d initial_pose = Eigen::Isometry3d::Identity();
  std::vector<fs::path> frames;
};

Setup prepare(const Options& options) {
  Setup setup;
  runtime::Parameters parameters("vigor_track");
  edge_tracker::declare_tracker_parameters(parameters, setup.config);
  if (!options.params_file.empty()) parameters.load_file(options.params_file);
  for (const auto& assignment : options.overrides) parameters.set_override(assignment);
  spdlog::debug("tracker parameters:\n{}", parameters.summary());

  if (!fs::is_regular_file(options.model)) {
    throw std::runtime_error(options.model + ": no such model file (--model)");
  }
  setup.visibility =
      std::make_shared<edge_tracker::BspVisibility>(scene::load_model(options.model));
  if (!fs::is_regular_file(options.camera)) {
    throw std::runtime_error(options.camera + ": no such camera file (--camera)");
  }
  setup.camera = geometry::CameraModel(geometry::load_camera_info_yaml(options.camera));
  setup.initial_pose = track_tool::parse_pose_argument(options.init_pose);
  setup.frames = track_tool::list_image_files(options.images);
  if (setup.frames.empty()) {
    throw std::runtime_error(options.images + ": no PNG, PGM, PPM or JPEG files (--images)");
  }
  if (!options.overlay.empty()) {
    std::error_code ec;
    fs::create_directories(options.overlay, ec);
    if (!fs::is_directory(options.overlay)) {
      throw std::runtime_error(options.overlay +
                               ": cannot create the overlay folder: " + ec.message());
    }
  }
  return setup;
}

int run(const Options& options) {
  Setup setup;
  std::ofstream file;
  try {
    setup = prepare(options);
    if (!options.out.empty()) {
      file.open(options.out);
      if (!file) throw std::runtime_error(options.out + ": cannot write the CSV file (--out)");
    }
  } catch (const std::exception& e) {
    std::cerr << "vigor track: " << e.what() << "\n";
    return kBadInput;
  }
  std::ostream& out = options.out.empty() ? std::cout : file;

  edge_tracker::EdgeTracker tracker(setup.visibility, setup.camera, setup.config);
  tracker.initialise(setup.initial_pose);
  track_tool::write_csv_header(out);

  const auto started = std::chrono::steady_clock::now();
  int tracking_frames = 0;
  for (size_t i = 0; i < setup.frames.size(); ++i) {
    const fs::path& path = setup.frames[i];
    track_tool::PoseRow row;
    row.frame = path.filename().string();
    std::string problem;
    const std::optional<cv::Mat> gray = track_tool::read_gray_image(path, problem);
    if (!gray) {
      // The tracker does not see the frame: its state stays as it was.
      row.status = edge_tracker::to_string(edge_tracker::TrackStatus::kLost);
      row.camera_from_object = tracker.pose();
      row.reason = problem;
      spdlog::warn("{}", problem);
    } else {
      // Frames stamped at the folder's rate: the tracker extrapolates the camera's motion.
      std::optional<int64_t> stamp;
      if (options.rate_hz > 0)
        stamp = static_cast<int64_t>(std::llround(i * 1e9 / options.rate_hz));
      const edge_tracker::TrackResult result = tracker.track(*gray, stamp);
      row.status = edge_tracker::to_string(result.status);
      row.camera_from_object = result.camera_from_object;
      row.residual_px = result.residual_px;
      row.inliers = result.nodes_matched;
      row.reason = result.reason;
      if (result.status == edge_tracker::TrackStatus::kTracking) ++tracking_frames;
      if (!options.overlay.empty()) {
        const geometry::CameraModel camera(result.intrinsics);
        const auto segments = setup.visibility->visible_segments(result.camera_from_object, camera);
        const cv::Mat picture = track_tool::draw_overlay(
            {*gray, result.camera_from_object, camera, segments, tracker.last_measurements(),
             tracker.last_weights(), setup.config.quality.inlier_weight});
        const fs::path target = fs::path(options.overlay) / (path.stem().string() + ".png");
        if (!cv::imwrite(target.string(), picture)) {
          spdlog::error("{}: cannot write the overlay", target.string());
        }
      }
    }
    track_tool::write_csv_row(out, row);
    const bool last = i + 1 == setup.frames.size();
    if (options.progress_every > 0 && ((i + 1) % options.progress_every == 0 || last)) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      std::cerr << "vigor track: " << i + 1 << "/" << setup.frames.size() << " frames, "
                << tracking_frames << " TRACKING, " << seconds << " s\n";
    }
  }
  out.flush();
  if (!out) {
    std::cerr << "vigor track: " << (options.out.empty() ? "stdout" : options.out)
              << ": write failed\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("vigor_track"));
  CLI::App app{
      "Track a CAD model through the image files of a folder (PNG, PGM, PPM, JPEG, in name "
      "order; other files are ignored) and write one CSV row per frame: frame, status, rotation "
      "vector rx ry rz (rad) and translation tx ty tz (m) of camera_from_object, residual (px), "
      "inliers, reason. An unreadable image gives a LOST row with the reason. Exit code 2 on "
      "bad input.",
      "vigor track"};
  Options options;
  app.add_option("--model", options.model,
                 "CAD model of the object: Wavefront .obj, ViSP .cao or STL .stl (metres)")
      ->required();
  app.add_option("--camera", options.camera,
                 "Camera file: a ROS camera_info YAML (image_width, image_height, camera_matrix, "
                 "distortion_model, distortion_coefficients; rectification_matrix and "
                 "projection_matrix optional) or OpenCV's calibration output (cv::FileStorage "
                 "YAML, XML or JSON with camera_matrix, distortion_coefficients, image_width, "
                 "image_height), told by content")
      ->required();
  app.add_option("--init-pose", options.init_pose,
                 "Initial camera_from_object: a file with a 4x4 matrix (row-major, 16 numbers) or "
                 "six numbers 'tx ty tz rx ry rz' (m, rotation vector in rad)")
      ->required()
      ->expected(1, 6);
  app.add_option("--images", options.images, "Folder of image files")->required();
  app.add_option("--out", options.out, "CSV file to write (default: stdout)");
  app.add_option("--overlay", options.overlay,
                 "Folder for one PNG per frame: visible model edges (yellow), nodes (green "
                 "inliers, red outliers)");
  app.add_option("--params", options.params_file, "YAML file of tracker parameters (tracker.*)");
  app.add_option("--set", options.overrides,
                 "Override a tracker parameter, e.g. --set tracker.sampling.spacing_px=8 "
                 "(repeatable)");
  app.add_option("--rate-hz", options.rate_hz,
                 "Frame rate of the images (s between frames: 1/rate): the tracker predicts the "
                 "camera's motion at constant velocity from it (0: no prediction)")
      ->check(CLI::Range(0.0, 10000.0))
      ->capture_default_str();
  app.add_option("--progress-every", options.progress_every,
                 "Print a progress line to stderr every N frames (0: never)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--log-level", options.log_level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kBadInput;
  }
  const auto level = spdlog::level::from_str(options.log_level);
  if (level == spdlog::level::off && options.log_level != "off") {
    std::cerr << "vigor track: --log-level: unknown level '" << options.log_level << "'\n";
    return kBadInput;
  }
  spdlog::set_level(level);
  return run(options);
}
