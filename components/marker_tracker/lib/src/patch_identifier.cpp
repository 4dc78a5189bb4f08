#include "vigor/marker_tracker/patch_identifier.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/calib3d.hpp>


namespace vigor::marker_tracker {

std::optional<Identification> identify_patches(const std::vector<Blob>& blobs_in,
                                               const stereo::PatchLayout& layout,
                                               const geometry::CameraModel& camera,
                                               const IdentifyOptions& options, std::string* why) {
  const std::size_t m = layout.size();
  if (blobs_in.size() < m) {
    if (why) {
      *why = std::to_string(blobs_in.size()) + " bright blobs, " + std::to_string(m) +
             " patches to find";
    }
    return std::nullopt;
  }
  // The roundest, then largest, blobs first: a glint is often a streak.
  std::vector<std::size_t> order(blobs_in.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return blobs_in[a].elongation < blobs_in[b].elongation;
  });
  if (order.size() > options.max_candidates) order.resize(options.max_candidates);

  std::vector<std::size_t> all(m);
  std::iota(all.begin(), all.end(), 0);
  // Every ordered choice of m candidates (permutations of every m-subset) ranked by SQPnP's fit
  // alone, then the best few refined by Levenberg-Marquardt and ranked again: refining all of
  // them made a search of six blobs take 70 ms, longer than a frame.
  struct Candidate {
    double rms;
    std::vector<std::size_t> blobs;
  };
  std::vector<Candidate> candidates;
  std::vector<bool> pick(order.size(), false);
  std::fill(pick.begin(), pick.begin() + static_cast<std::ptrdiff_t>(m), true);
  std::vector<Eigen::Vector2d> pixels(m);
  using stereo::fit_patch_pose;
  do {
    std::vector<std::size_t> subset;
    for (std::size_t i = 0; i < order.size(); ++i) {
      if (pick[i]) subset.push_back(order[i]);
    }
    std::sort(subset.begin(), subset.end());
    do {
      for (std::size_t k = 0; k < m; ++k) pixels[k] = blobs_in[subset[k]].centre;
      const auto pose = fit_patch_pose(layout, camera, all, pixels, std::nullopt, false);
      if (pose) candidates.push_back({pose->rms_px, subset});
    } while (std::next_permutation(subset.begin(), subset.end()));
  } while (std::prev_permutation(pick.begin(), pick.end()));
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.rms < b.rms; });
  constexpr std::size_t kRefined = 8;
  std::optional<Identification> best;
  double runner_up = std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (c >= kRefined) {
      runner_up = std::min(runner_up, candidates[c].rms);  // an upper bound: not refined
      break;
    }
    for (std::size_t k = 0; k < m; ++k) pixels[k] = blobs_in[candidates[c].blobs[k]].centre;
    const auto pose = fit_patch_pose(layout, camera, all, pixels, std::nullopt);
    if (!pose) continue;
    if (!best || pose->rms_px < best->pose.rms_px) {
      if (best) runner_up = std::min(runner_up, best->pose.rms_px);
      best = Identification{};
      best->pose = *pose;
      best->blob_of_patch.assign(candidates[c].blobs.begin(), candidates[c].blobs.end());
    } else {
      runner_up = std::min(runner_up, pose->rms_px);
    }
  }

  if (!best || best->pose.rms_px > options.max_rms_px) {
    if (why) {
      *why = best ? "the best fit of the patch layout is " + std::to_string(best->pose.rms_px) +
                        " px rms (limit " + std::to_string(options.max_rms_px) + ")"
                  : "no pose of the patch layout fits the bright blobs";
    }
    return std::nullopt;
  }
  if (runner_up < options.ambiguity_ratio * std::max(best->pose.rms_px, 0.05)) {
    if (why) {
      *why = "ambiguous: two orderings of the patches fit (" + std::to_string(best->pose.rms_px) +
             " and " + std::to_string(runner_up) + " px rms)";
    }
    return std::nullopt;
  }
  best->runner_up_rms_px = runner_up;
  return best;
}

}  // namespace vigor::marker_tracker
