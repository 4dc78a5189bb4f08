// The tracker on images and CAD files nobody here made: ViSP's reference data (Debian's
// visp-images-data), each sequence from the start ViSP's own example uses, with ViSP's tracker
// beside ours on the same frames where it is installed.
//   tracker_real_video   the real cube video (cube.cao, cube_and_cylinder.cao): no ground truth;
//                        lost frames, re-initialisations, the consistency figure, the agreement
//                        of the two trackers
//   tracker_groundtruth  the rendered castle (chateau.cao, two parts, non-planar faces) with its
//                        per-frame camera poses: from the exact first pose and from `runs`
//                        starts 5 mm / 2 deg off it in random directions
// Errors count every frame a tracker does not report lost (INITIALISING frames too: a pose that
// is published is a pose someone may use).
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <vigor/geometry/se3.hpp>
#include <vigor/scene/model.hpp>

#include "experiment_registry.hpp"
#include "tracker_runs.hpp"

using nlohmann::json;
using namespace vigor;
using experiments::ExperimentOptions;

namespace {

std::string data_root() {
  const auto root = experiments::visp_data_root();
  if (!root) throw std::runtime_error(experiments::visp_data_missing());
  return *root;
}

void truncate(experiments::VispSequence& s, int frames) {
  if (frames > 0 && static_cast<size_t>(frames) < s.frames.size()) {
    s.frames.resize(frames);
    if (!s.truth.empty()) s.truth.resize(frames);
  }
}

// Ours and, where installed, ViSP from one start; both results, each against the other.
void run_both(const experiments::VispSequence& s, const std::vector<cv::Mat>& images,
              const scene::Model& model, const std::string& start_label,
              const std::vector<Eigen::Isometry3d>& starts, json& out) {
  std::vector<experiments::SequenceRun> ours, visp;
  for (const Eigen::Isometry3d& start : starts) {
    ours.push_back(experiments::run_ours(s, images, model, start));
    if (experiments::have_visp()) visp.push_back(experiments::run_visp(s, images, start));
  }
  const experiments::SequenceRun* reference = visp.size() == 1 ? &visp.front() : nullptr;
  out.push_back(experiments::summarise(s, start_label, ours, model, reference));
  if (!visp.empty()) {
    out.push_back(experiments::summarise(s, start_label, visp, model,
                                         ours.size() == 1 ? &ours.front() : nullptr));
  } else {
    spdlog::warn("built without ViSP: its tracker is not beside ours");
  }
}

json tracker_real_video(const ExperimentOptions& options) {
  json out = json::array();
  for (auto& s : experiments::visp_sequences(data_root(), true)) {
    truncate(s, options.frames);
    const scene::Model model = scene::load_model(s.model);
    spdlog::info("{}: {} frames, model {}", s.name, s.frames.size(), s.model);
    run_both(s, experiments::read_frames(s), model, "example", {s.start}, out);
  }
  return out;
}

json tracker_groundtruth(const ExperimentOptions& options) {
  const int perturbed = options.runs > 0 ? options.runs : 5;
  const double mm = options.parameter("perturbation_mm"),
               deg = options.parameter("perturbation_deg");
  json out = json::array();
  std::mt19937 rng(options.seed);
  std::normal_distribution<double> normal;
  for (auto& s : experiments::visp_sequences(data_root(), false)) {
    truncate(s, options.frames);
    const scene::Model model = scene::load_model(s.model);
    const std::vector<cv::Mat> images = experiments::read_frames(s);
    spdlog::info("{}: {} frames, model {}", s.name, s.frames.size(), s.model);
    run_both(s, images, model, "exact", {s.truth.front()}, out);
    std::vector<Eigen::Isometry3d> starts;
    for (int i = 0; i < perturbed; ++i) {
      Eigen::Vector3d t, r;
      for (int k = 0; k < 3; ++k) {
        t(k) = normal(rng);
        r(k) = normal(rng);
      }
      geometry::Vector6d xi;
      xi << t.normalized() * mm * 1e-3, r.normalized() * deg * std::numbers::pi / 180;
      starts.push_back(s.truth.front() * geometry::se3_exp(xi));
    }
    run_both(s, images, model, "perturbed", starts, out);
  }
  return out;
}

const experiments::Registration real_video{
    "tracker_real_video",
    {"ours (and ViSP's where installed) on ViSP's real cube video from its example's start: "
     "lost frames, re-initialisations, consistency, agreement (needs visp-images-data)",
     tracker_real_video}};

const experiments::Registration groundtruth{
    "tracker_groundtruth",
    {"ours (and ViSP's where installed) on ViSP's rendered castle against its ground truth, from "
     "the exact first pose and from --runs perturbed ones (needs visp-images-data)",
     tracker_groundtruth,
     {{"perturbation_mm", {5, "translation of the perturbed starts (mm)"}},
      {"perturbation_deg", {2, "rotation of the perturbed starts (deg)"}}}}};

}  // namespace
