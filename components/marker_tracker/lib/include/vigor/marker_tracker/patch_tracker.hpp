#pragma once
// The control patches of one camera from image to image. While tracking, each patch is looked
// for in a small window around where it is predicted (its last position moved by its last image
// velocity, or, for a hidden one, the layout projected with the last pose), and the patches'
// identities carry over; the found ones must still fit one rigid pose of the layout (the worst
// is dropped until they do), so that a reflection near a hidden patch is not taken for it. With
// fewer than `min_tracked` patches left, or none yet, the whole image is searched and the
// patches identified from geometry alone (patch_identifier.hpp).
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/marker_tracker/blob_detector.hpp"
#include "vigor/marker_tracker/patch_identifier.hpp"
#include "vigor/stereo/patch_layout.hpp"

namespace vigor::marker_tracker {

struct PatchTrackerOptions {
  BlobOptions blobs;
  IdentifyOptions identify;
  double search_radius_px = 20;  // window half-size around each prediction while tracking
  double max_rms_px = 1.0;       // the tracked patches' fit to one pose of the layout
  std::size_t min_tracked = 3;   // fewer: searching again
};

enum class PatchTrackState { kSearching, kTracking };

struct PatchPoint {
  std::uint32_t id = 0;  // layout index + 1
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  bool valid = false;    // false: not seen in this image (pixel: the prediction, if any)
};

struct PatchObservation {
  std::vector<PatchPoint> points;  // one per layout patch, in layout order
  PatchTrackState state = PatchTrackState::kSearching;
  std::string reason;              // why not all patches are valid ("" when they are)
  std::size_t visible = 0;
  bool searched_whole_image = false;
  std::optional<PatchPose> pose;   // camera_from_flange from the valid patches
};

class PatchTracker {
 public:
  PatchTracker(stereo::PatchLayout layout, geometry::CameraModel camera,
               PatchTrackerOptions options);

  PatchObservation update(const cv::Mat& gray, std::int64_t stamp_ns);
  void reset();
  const stereo::PatchLayout& layout() const { return layout_; }
  const geometry::CameraModel& camera() const { return camera_; }

 private:
  PatchObservation search(const cv::Mat& gray, std::string reason);
  std::optional<PatchObservation> track(const cv::Mat& gray, double dt_s, std::string* why);
  void remember(const PatchObservation& o, std::int64_t stamp_ns);

  stereo::PatchLayout layout_;
  geometry::CameraModel camera_;
  PatchTrackerOptions options_;
  bool tracking_ = false;
  std::vector<std::optional<Eigen::Vector2d>> last_, velocity_;  // per patch, px and px/s
  std::optional<Eigen::Isometry3d> last_pose_;
  std::int64_t last_stamp_ns_ = 0;
};

}  // namespace vigor::marker_tracker
