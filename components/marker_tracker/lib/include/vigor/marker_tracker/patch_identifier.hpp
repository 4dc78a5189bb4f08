#pragma once
// Which blob is which patch, from geometry alone (the patches look alike): every ordered choice
// of blobs for the layout's patches is tried, the effector's pose fitted to it (PnP on the
// calibrated camera), and the choice kept whose reprojection fits within `max_rms_px` and beats
// the runner-up clearly; reflections and other bright things fit no rigid pose of the layout.
// The layout has no symmetry (stereo::layout_problem), so only one ordering fits.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/marker_tracker/blob_detector.hpp"
#include "vigor/stereo/patch_layout.hpp"
#include "vigor/stereo/patch_pose.hpp"

namespace vigor::marker_tracker {

using stereo::PatchPose;

struct Identification {
  std::vector<int> blob_of_patch;  // per layout patch: index into the blobs
  PatchPose pose;
  double runner_up_rms_px = 0;     // the best other ordering's fit (infinity if none)
};

struct IdentifyOptions {
  double max_rms_px = 1.0;        // a fit worse than this is no identification
  double ambiguity_ratio = 3.0;   // the runner-up must fit this many times worse
  std::size_t max_candidates = 8; // the most patch-like blobs tried (8 of them: 1680 orderings)
};

// nullopt, with `why`, when fewer blobs than patches are seen, nothing fits, or two orderings fit
// alike.
std::optional<Identification> identify_patches(const std::vector<Blob>& blobs,
                                               const stereo::PatchLayout& layout,
                                               const geometry::CameraModel& camera,
                                               const IdentifyOptions& options,
                                               std::string* why = nullptr);

}  // namespace vigor::marker_tracker
