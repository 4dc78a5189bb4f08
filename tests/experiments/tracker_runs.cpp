#include "tracker_runs.hpp"

#include <algorithm>
#include <chrono>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vigor/edge_tracker/bsp_visibility.hpp>
#include <vigor/edge_tracker/edge_tracker.hpp>
#include <vigor/geometry/se3.hpp>

#include "percentile.hpp"
#include "scenes.hpp"

namespace vigor::experiments {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int64_t kFramePeriodNs = 40'000'000;  // 25 Hz

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

double image_distance(const scene::Model& model, const geometry::CameraModel& camera,
                      const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  double sum = 0;
  int n = 0;
  // The ends of the model's edges: a file's points that no face uses (a ViSP cylinder's axis)
  // are not the object.
  for (const scene::Edge& e : model.edges) {
    const Eigen::Vector3d& v = model.vertices[e.a];
    Eigen::Vector2d pa, pb;
    if (!camera.project(a * v, pa) || !camera.project(b * v, pb)) continue;
    sum += (pa - pb).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(sum / n) : 0;
}

std::vector<cv::Mat> read_frames(const VispSequence& sequence) {
  std::vector<cv::Mat> images;
  for (const std::string& f : sequence.frames) {
    cv::Mat m = cv::imread(f, cv::IMREAD_GRAYSCALE);
    if (m.empty()) throw std::runtime_error(f + ": not a readable image");
    images.push_back(std::move(m));
  }
  return images;
}

SequenceRun run_ours(const VispSequence& sequence, const std::vector<cv::Mat>& images,
                     const scene::Model& model, const Eigen::Isometry3d& start) {
  const geometry::CameraModel camera(sequence.camera);
  edge_tracker::EdgeTracker tracker(std::make_shared<edge_tracker::BspVisibility>(model), camera);
  tracker.initialise(start);
  SequenceRun run{"ours", {}, 0};
  bool was_lost = false;
  for (size_t i = 0; i < images.size(); ++i) {
    const auto t0 = Clock::now();
    const edge_tracker::TrackResult r = tracker.track(images[i], i * kFramePeriodNs);
    FrameEstimate f;
    f.ms = ms_since(t0);
    f.lost = r.status == edge_tracker::TrackStatus::kLost;
    f.usable = r.status == edge_tracker::TrackStatus::kTracking;
    f.pose = r.camera_from_object;
    if (was_lost && !f.lost) ++run.reinitialised;
    was_lost = f.lost;
    run.frames.push_back(f);
  }
  return run;
}

bool have_visp() {
#ifdef VIGOR_HAVE_VISP
  return true;
#else
  return false;
#endif
}

SequenceRun run_visp([[maybe_unused]] const VispSequence& sequence,
                     [[maybe_unused]] const std::vector<cv::Mat>& images,
                     [[maybe_unused]] const Eigen::Isometry3d& start) {
#ifndef VIGOR_HAVE_VISP
  throw std::runtime_error("built without ViSP (libvisp-mbt-dev)");
#else
  VispEdgeTracker tracker(sequence.model, sequence.camera, sequence.visp_settings);
  SequenceRun run{"visp", {}, 0};
  Eigen::Isometry3d last_usable = start;
  bool needs_init = true;
  for (size_t i = 0; i < images.size(); ++i) {
    const auto t0 = Clock::now();
    if (needs_init) {
      if (i > 0) ++run.reinitialised;
      tracker.initialise(images[i], last_usable);
    }
    const VispTrackResult v = tracker.track(images[i]);
    FrameEstimate f;
    f.ms = ms_since(t0);
    f.lost = v.lost;
    f.usable = !v.lost;
    f.pose = v.camera_from_object;
    needs_init = v.lost;
    if (!v.lost) last_usable = v.camera_from_object;
    run.frames.push_back(f);
  }
  return run;
#endif
}

nlohmann::json summarise(const VispSequence& sequence, const std::string& start,
                         const std::vector<SequenceRun>& runs, const scene::Model& model,
                         const SequenceRun* reference) {
  if (runs.empty()) throw std::logic_error("summarise: no run");
  const geometry::CameraModel camera(sequence.camera);
  int frames = 0, lost = 0, usable = 0, reinitialised = 0;
  double ms = 0, sum_mm = 0, max_mm = 0, max_deg = 0, usable_max_mm = 0, usable_max_deg = 0;
  int counted = 0;
  std::vector<double> unexplained_px, vs_reference_mm, vs_reference_deg;
  for (const SequenceRun& run : runs) {
    reinitialised += run.reinitialised;
    for (size_t i = 0; i < run.frames.size(); ++i) {
      const FrameEstimate& f = run.frames[i];
      ++frames;
      ms += f.ms;
      lost += f.lost;
      usable += f.usable;
      if (f.lost) continue;
      if (!sequence.truth.empty()) {
        const PoseError e = pose_error(f.pose, sequence.truth[i]);
        sum_mm += e.mm;
        max_mm = std::max(max_mm, e.mm);
        max_deg = std::max(max_deg, e.deg);
        if (f.usable) {
          usable_max_mm = std::max(usable_max_mm, e.mm);
          usable_max_deg = std::max(usable_max_deg, e.deg);
        }
        ++counted;
      }
      // Consistency: the pose against the constant-velocity extrapolation of the two before it.
      if (i >= 2 && !run.frames[i - 1].lost && !run.frames[i - 2].lost) {
        const Eigen::Isometry3d& p1 = run.frames[i - 1].pose;
        const Eigen::Isometry3d& p2 = run.frames[i - 2].pose;
        const Eigen::Isometry3d predicted =
            geometry::se3_exp(geometry::se3_log(p1 * p2.inverse())) * p1;
        unexplained_px.push_back(image_distance(model, camera, f.pose, predicted));
      }
      if (reference && i < reference->frames.size() && f.usable && reference->frames[i].usable) {
        const PoseError e = pose_error(f.pose, reference->frames[i].pose);
        vs_reference_mm.push_back(e.mm);
        vs_reference_deg.push_back(e.deg);
      }
    }
  }
  nlohmann::json j = {{"sequence", sequence.name},
                      {"start", start},
                      {"tracker", runs.front().tracker},
                      {"runs", runs.size()},
                      {"frames", frames},
                      {"usable", usable},
                      {"lost", lost},
                      {"reinitialised", reinitialised},
                      {"ms_per_frame", frames ? ms / frames : 0},
                      {"unexplained_motion_p50_px", percentile(unexplained_px, 0.5)},
                      {"unexplained_motion_p99_px", percentile(unexplained_px, 0.99)},
                      {"unexplained_motion_max_px", percentile(unexplained_px, 1.0)}};
  if (!sequence.truth.empty()) {
    j["mean_translation_mm"] = counted ? sum_mm / counted : 0;
    j["max_translation_mm"] = max_mm;
    j["max_rotation_deg"] = max_deg;
    // Over the frames the tracker vouched for (ours: TRACKING) only.
    j["usable_max_translation_mm"] = usable_max_mm;
    j["usable_max_rotation_deg"] = usable_max_deg;
  }
  if (reference && !vs_reference_mm.empty()) {
    j["vs_" + reference->tracker + "_frames"] = vs_reference_mm.size();
    j["vs_" + reference->tracker + "_p50_mm"] = percentile(vs_reference_mm, 0.5);
    j["vs_" + reference->tracker + "_max_mm"] = percentile(vs_reference_mm, 1.0);
    j["vs_" + reference->tracker + "_max_deg"] = percentile(vs_reference_deg, 1.0);
  }
  return j;
}

}  // namespace vigor::experiments
