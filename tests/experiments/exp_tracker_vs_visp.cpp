// tracker_vs_visp (issue 3): our edge tracker and ViSP's vpMbGenericTracker (edges only) on the
// same rendered frames of the mock-up, the same model (exported to ViSP's .cao), the same camera
// and the same start, 5 mm / 2 deg off the first frame's true pose. Sequences:
//   still             tracker_jitter's view (0.30 m, sigma 2 noise, table clutter), 100 frames
//   moving_plain      tracker_sequence's camera path, sigma 2 noise, uniform background
//   sequence          tracker_sequence itself: path, noise, clutter, 20 % occlusion mid-run
// ViSP runs twice on every frame: with its scan-line visibility test (`visp`) and with back-face
// culling only (`visp_no_scanline`). Per tracker: errors over the frames it reports usable (ours:
// TRACKING; ViSP: no exception and projection error under its threshold) after the first
// `kWarmUp`, lost frames, time per frame (ViSP's includes copying the image into a vpImage, a few
// tens of microseconds). After a lost frame each tracker restarts from its last usable pose.
// Built without ViSP (Debian's libvisp-mbt-dev), the experiment only says so and fails.
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "experiment_registry.hpp"

#ifdef VIGOR_HAVE_VISP
#include <vigor/edge_tracker/bsp_visibility.hpp>
#include <vigor/edge_tracker/edge_tracker.hpp>
#include <vigor/scene/model.hpp>
#include <vigor/scene/renderer.hpp>

#include "scenes.hpp"
#include "visp_edge_tracker.hpp"
#endif

using nlohmann::json;
using vigor::experiments::ExperimentOptions;

namespace {

constexpr const char* kName = "tracker_vs_visp";

#ifndef VIGOR_HAVE_VISP

json without_visp(const ExperimentOptions&) {
  throw std::runtime_error(
      "built without ViSP: install libvisp-mbt-dev (VIGOR_WITH_VISP=1 deploy/install-deps.sh), "
      "then re-run cmake and rebuild vigor_experiment");
}

const vigor::experiments::Registration registration{
    kName, {"ours vs ViSP's edge tracker (not available: built without ViSP)", without_visp}};

#else

using namespace vigor;
using experiments::pose_error;
using experiments::PoseError;

constexpr double kStartMm = 5.0, kStartDeg = 2.0;  // issue 3: start at least 5 mm / 2 deg off
constexpr int kWarmUp = 3;  // frames left out of the errors: ours' frames_to_confirm, for both
constexpr double kGoodMm = 2.0, kGoodDeg = 1.0;  // tracker_sequence's false_good bounds

struct Sequence {
  std::string name;
  std::vector<Eigen::Isometry3d> truth;
  scene::RenderOptions render;
  double occlusion_fraction = 0;  // over frames [occluded_from, occluded_to)
  int occluded_from = 0, occluded_to = 0;
};

// One tracker's figures over a sequence.
class Score {
 public:
  // `usable`: a pose the tracker vouches for; `lost`: a failure it reports (ours may also be
  // neither: INITIALISING, confirming a fresh start).
  void add(int frame, bool usable, bool lost, const Eigen::Isometry3d& estimate,
           const Eigen::Isometry3d& truth, double seconds, const std::string& lost_reason) {
    ++frames_;
    seconds_ += seconds;
    if (lost) {
      ++lost_;
      if (first_lost_.empty()) first_lost_ = "frame " + std::to_string(frame) + ": " + lost_reason;
    }
    if (!usable || frame < kWarmUp) return;
    const PoseError e = pose_error(estimate, truth);
    ++counted_;
    if (e.mm > kGoodMm || e.deg > kGoodDeg) ++false_good_;
    sum_mm_ += e.mm;
    sum_deg_ += e.deg;
    max_mm_ = std::max(max_mm_, e.mm);
    max_deg_ = std::max(max_deg_, e.deg);
  }
  double mean_mm() const { return counted_ ? sum_mm_ / counted_ : 0; }
  double mean_deg() const { return counted_ ? sum_deg_ / counted_ : 0; }
  double ms_per_frame() const { return frames_ ? 1e3 * seconds_ / frames_ : 0; }

  json to_json() const {
    return {{"mean_translation_mm", mean_mm()}, {"max_translation_mm", max_mm_},
            {"mean_rotation_deg", mean_deg()},  {"max_rotation_deg", max_deg_},
            {"ms_per_frame", ms_per_frame()},   {"lost", lost_},
            {"usable_frames_scored", counted_}, {"false_good", false_good_},
            {"first_lost", first_lost_}};
  }
  // Figures on which `this` is not better than `other`: errors and time not strictly lower, more
  // lost or false_good frames. A tracker with no usable frame has no error to be better with.
  std::vector<std::string> worse_than(const Score& other) const {
    std::vector<std::string> worse;
    const bool scored = counted_ > 0 || other.counted_ == 0;
    if (!scored || mean_mm() >= other.mean_mm()) worse.push_back("mean_translation_mm");
    if (!scored || max_mm_ >= other.max_mm_) worse.push_back("max_translation_mm");
    if (!scored || mean_deg() >= other.mean_deg()) worse.push_back("mean_rotation_deg");
    if (ms_per_frame() >= other.ms_per_frame()) worse.push_back("ms_per_frame");
    if (lost_ > other.lost_) worse.push_back("lost");
    if (false_good_ > other.false_good_) worse.push_back("false_good");
    return worse;
  }

 private:
  int frames_ = 0, lost_ = 0, counted_ = 0, false_good_ = 0;
  double sum_mm_ = 0, max_mm_ = 0, sum_deg_ = 0, max_deg_ = 0, seconds_ = 0;
  std::string first_lost_;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// ViSP's tracker under one configuration, restarted like ours: after a lost frame the next one
// starts again from the last usable pose (ViSP itself has no recovery).
struct VispRun {
  std::string name;
  experiments::VispEdgeTracker tracker;
  Score score;
  bool needs_init = true;
  Eigen::Isometry3d last_usable;

  VispRun(std::string run_name, const std::string& cao, const geometry::CameraIntrinsics& camera,
          const experiments::VispEdgeSettings& settings, const Eigen::Isometry3d& start)
      : name(std::move(run_name)), tracker(cao, camera, settings), last_usable(start) {}

  void track(int frame, const cv::Mat& image, const Eigen::Isometry3d& truth) {
    const auto t0 = std::chrono::steady_clock::now();
    if (needs_init) tracker.initialise(image, last_usable);
    const experiments::VispTrackResult v = tracker.track(image);
    const double seconds = seconds_since(t0);
    needs_init = v.lost;
    if (!v.lost) last_usable = v.camera_from_object;
    score.add(frame, !v.lost, v.lost, v.camera_from_object, truth, seconds, v.reason);
  }
};

using VispConfigurations = std::vector<std::pair<std::string, experiments::VispEdgeSettings> >;

json run(const Sequence& sequence, const scene::Model& model, const std::string& cao,
         const geometry::CameraModel& camera, const VispConfigurations& configurations) {
  scene::SceneRenderer renderer(model, camera, sequence.render);
  scene::RenderOptions occluded = sequence.render;
  occluded.occlusion.fraction = sequence.occlusion_fraction;
  scene::SceneRenderer occluding_renderer(model, camera, occluded);

  const Eigen::Isometry3d start =
      experiments::offset_pose(sequence.truth.front(), kStartMm, kStartDeg);
  edge_tracker::EdgeTracker ours(std::make_shared<edge_tracker::BspVisibility>(model), camera);
  ours.initialise(start);
  Score ours_score;
  std::vector<std::unique_ptr<VispRun> > visps;
  for (const auto& [name, settings] : configurations)
    visps.push_back(std::make_unique<VispRun>(name, cao, camera.intrinsics(), settings, start));

  const int frames = static_cast<int>(sequence.truth.size());
  for (int i = 0; i < frames; ++i) {
    const Eigen::Isometry3d& truth = sequence.truth[i];
    const bool occlude = i >= sequence.occluded_from && i < sequence.occluded_to;
    const cv::Mat image = (occlude ? occluding_renderer : renderer).render(truth).image;

    const auto t0 = std::chrono::steady_clock::now();
    const edge_tracker::TrackResult r = ours.track(image);
    ours_score.add(i, r.status == edge_tracker::TrackStatus::kTracking,
                   r.status == edge_tracker::TrackStatus::kLost, r.camera_from_object, truth,
                   seconds_since(t0), r.reason);
    for (auto& visp : visps) visp->track(i, image, truth);
  }
  json result = {{"sequence", sequence.name}, {"frames", frames}, {"ours", ours_score.to_json()}};
  for (const auto& visp : visps) {
    result[visp->name] = visp->score.to_json();
    result["ours_not_better_than_" + visp->name + "_on"] = ours_score.worse_than(visp->score);
  }
  if (sequence.occlusion_fraction > 0)
    result["occluded_frames"] = {sequence.occluded_from, sequence.occluded_to};
  return result;
}

json settings_json(const experiments::VispEdgeSettings& s) {
  return {{"mask_size", s.mask_size},
          {"mask_number", s.mask_number},
          {"range_px", s.range},
          {"likelihood_threshold", s.threshold},
          {"mu1", s.mu1},
          {"mu2", s.mu2},
          {"sample_step_px", s.sample_step},
          {"angle_appear_deg", s.angle_appear_deg},
          {"angle_disappear_deg", s.angle_disappear_deg},
          {"clipping_m", {s.near_clipping_m, s.far_clipping_m}},
          {"fov_clipping", s.fov_clipping},
          {"scanline_visibility", s.scanline_visibility},
          {"good_moving_edges_ratio", s.good_moving_edges_ratio},
          {"lost_projection_error_deg", s.lost_projection_error_deg}};
}

json tracker_vs_visp(const ExperimentOptions& options) {
  const scene::Model model =
      scene::load_model(experiments::source_path("deploy/models/ship_part.obj"));
  const geometry::CameraModel camera{geometry::CameraIntrinsics{}};  // 640x480, f 800, undistorted
  const std::string cao = (std::filesystem::temp_directory_path() /
                           ("vigor_tracker_vs_visp_" + std::to_string(::getpid()) + ".cao"))
                              .string();
  model.export_cao(cao);
  // ViSP with its scan-line visibility test (hidden edges removed, as our BSP does) and without it
  // (back-face culling only: ViSP's fast mode, ~10x faster here but blind to self-occlusion).
  const experiments::VispEdgeSettings settings;
  experiments::VispEdgeSettings backface_only = settings;
  backface_only.scanline_visibility = false;
  const VispConfigurations configurations = {{"visp", settings},
                                             {"visp_no_scanline", backface_only}};

  std::vector<Sequence> sequences;
  {
    Sequence still{"still", {}, {}};  // tracker_jitter's view and rendering
    const Eigen::Vector3d target(0.06, 0, 0.01);
    const Eigen::Vector3d eye = target + 0.30 * Eigen::Vector3d(0.45, -0.62, 0.65).normalized();
    still.truth.assign(options.frames > 0 ? options.frames : 100,
                       experiments::look_at(eye, target));
    still.render.noise_sigma = 2.0;
    sequences.push_back(still);
  }
  experiments::TrajectorySpec spec;
  if (options.frames > 0) spec.frames = options.frames;
  const experiments::Trajectory path = experiments::make_trajectory(spec);
  Sequence plain{"moving_plain", path.camera_from_object, {}};
  plain.render.noise_sigma = 2.0;
  plain.render.background.textured = false;
  sequences.push_back(plain);
  Sequence cluttered{"sequence", path.camera_from_object, {}};  // tracker_sequence's conditions
  cluttered.render.noise_sigma = 2.0;
  cluttered.render.background.textured = true;
  cluttered.occlusion_fraction = 0.20;
  cluttered.occluded_from = spec.frames * 2 / 5;
  cluttered.occluded_to = spec.frames * 3 / 5;
  sequences.push_back(cluttered);

  json results = json::array();
  bool ours_better_everywhere = true;
  for (const Sequence& s : sequences) {
    results.push_back(run(s, model, cao, camera, configurations));
    for (const auto& [name, unused] : configurations)
      ours_better_everywhere =
          ours_better_everywhere && results.back()["ours_not_better_than_" + name + "_on"].empty();
  }
  std::filesystem::remove(cao);
  return {{"experiment", kName},
          {"visp_version", experiments::visp_version()},
          {"visp_settings", settings_json(settings)},
          {"visp_no_scanline_settings", "as visp_settings with scanline_visibility false"},
          {"start_offset", {{"mm", kStartMm}, {"deg", kStartDeg}}},
          {"warm_up_frames", kWarmUp},
          {"trajectory",
           {{"distance_m", {path.min_distance, path.max_distance}},
            {"peak_speed_m_s", path.peak_speed},
            {"peak_rate_deg_s", path.peak_rate_deg}}},
          {"sequences", results},
          {"ours_better_on_every_figure", ours_better_everywhere}};
}

const experiments::Registration registration{
    kName,
    {"ours vs ViSP's vpMbGenericTracker (edges) on the same frames: still, moving, "
     "moving with clutter and occlusion",
     tracker_vs_visp}};

#endif

}  // namespace
