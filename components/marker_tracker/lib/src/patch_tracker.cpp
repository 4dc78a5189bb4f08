#include "vigor/marker_tracker/patch_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vigor::marker_tracker {

PatchTracker::PatchTracker(stereo::PatchLayout layout, geometry::CameraModel camera,
                           PatchTrackerOptions options)
    : layout_(std::move(layout)), camera_(std::move(camera)), options_(options) {
  reset();
}

void PatchTracker::reset() {
  tracking_ = false;
  last_.assign(layout_.size(), std::nullopt);
  velocity_.assign(layout_.size(), std::nullopt);
  last_pose_.reset();
  last_stamp_ns_ = 0;
}

PatchObservation PatchTracker::update(const cv::Mat& gray, std::int64_t stamp_ns) {
  PatchObservation out;
  std::string why;
  if (tracking_) {
    const double dt = last_stamp_ns_ > 0 ? std::clamp((stamp_ns - last_stamp_ns_) * 1e-9, 0.0, 1.0)
                                         : 0.0;
    if (auto tracked = track(gray, dt, &why)) {
      out = std::move(*tracked);
    } else {
      out = search(gray, "lost while tracking (" + why + ")");
    }
  } else {
    out = search(gray, "");
  }
  remember(out, stamp_ns);
  return out;
}

PatchObservation PatchTracker::search(const cv::Mat& gray, std::string reason) {
  PatchObservation out;
  out.searched_whole_image = true;
  out.points.resize(layout_.size());
  for (std::size_t i = 0; i < layout_.size(); ++i) out.points[i].id = stereo::PatchLayout::id_of(i);
  const auto blobs = detect_blobs(gray, cv::Rect(0, 0, gray.cols, gray.rows), options_.blobs);
  std::string why;
  const auto found = identify_patches(blobs, layout_, camera_, options_.identify, &why);
  if (!found) {
    out.state = PatchTrackState::kSearching;
    out.reason = (reason.empty() ? "" : reason + "; ") + "searching: " + why;
    return out;
  }
  for (std::size_t i = 0; i < layout_.size(); ++i) {
    out.points[i].pixel = blobs[static_cast<std::size_t>(found->blob_of_patch[i])].centre;
    out.points[i].valid = true;
  }
  out.visible = layout_.size();
  out.pose = found->pose;
  out.state = PatchTrackState::kTracking;
  return out;
}

std::optional<PatchObservation> PatchTracker::track(const cv::Mat& gray, double dt_s,
                                                    std::string* why) {
  const std::size_t m = layout_.size();
  PatchObservation out;
  out.points.resize(m);
  // Where each patch should be now.
  std::vector<std::optional<Eigen::Vector2d>> predicted(m);
  for (std::size_t i = 0; i < m; ++i) {
    out.points[i].id = stereo::PatchLayout::id_of(i);
    if (last_[i]) {
      predicted[i] = *last_[i] + velocity_[i].value_or(Eigen::Vector2d::Zero()) * dt_s;
    } else if (last_pose_) {
      Eigen::Vector2d p;
      if (camera_.project(*last_pose_ * layout_.positions[i], p)) predicted[i] = p;
    }
    if (predicted[i]) out.points[i].pixel = *predicted[i];
  }
  // The nearest blob in each window; a blob claimed twice goes to the nearer prediction.
  const double r = options_.search_radius_px;
  std::vector<std::optional<Blob>> chosen(m);
  for (std::size_t i = 0; i < m; ++i) {
    if (!predicted[i]) continue;
    const Eigen::Vector2d& c = *predicted[i];
    const cv::Rect window(static_cast<int>(std::floor(c.x() - r)),
                          static_cast<int>(std::floor(c.y() - r)),
                          static_cast<int>(2 * r) + 2, static_cast<int>(2 * r) + 2);
    double best = std::numeric_limits<double>::infinity();
    for (const Blob& b : detect_blobs(gray, window, options_.blobs)) {
      const double d = (b.centre - c).norm();
      if (d <= r && d < best) {
        best = d;
        chosen[i] = b;
      }
    }
  }
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t j = i + 1; j < m; ++j) {
      if (!chosen[i] || !chosen[j] || (chosen[i]->centre - chosen[j]->centre).norm() > 1e-9) {
        continue;
      }
      const double di = (chosen[i]->centre - *predicted[i]).norm();
      const double dj = (chosen[j]->centre - *predicted[j]).norm();
      (di <= dj ? chosen[j] : chosen[i]).reset();
    }
  }
  // One rigid pose of the layout must explain them; drop the worst until it does.
  std::vector<std::size_t> indices;
  std::vector<Eigen::Vector2d> pixels;
  for (std::size_t i = 0; i < m; ++i) {
    if (chosen[i]) {
      indices.push_back(i);
      pixels.push_back(chosen[i]->centre);
    }
  }
  std::optional<PatchPose> pose;
  while (indices.size() >= options_.min_tracked) {
    pose = fit_patch_pose(layout_, camera_, indices, pixels, last_pose_);
    if (pose && pose->rms_px <= options_.max_rms_px) break;
    if (!pose) {
      pose.reset();
      break;
    }
    // The patch farthest from the fitted projection.
    std::size_t worst = 0;
    double worst_error = -1;
    for (std::size_t k = 0; k < indices.size(); ++k) {
      Eigen::Vector2d projected;
      camera_.project(pose->camera_from_flange * layout_.positions[indices[k]], projected);
      const double e = (projected - pixels[k]).norm();
      if (e > worst_error) {
        worst_error = e;
        worst = k;
      }
    }
    indices.erase(indices.begin() + static_cast<std::ptrdiff_t>(worst));
    pixels.erase(pixels.begin() + static_cast<std::ptrdiff_t>(worst));
    pose.reset();
  }
  if (!pose || indices.size() < options_.min_tracked) {
    if (why) {
      *why = std::to_string(indices.size()) + " patches found where predicted, " +
             std::to_string(options_.min_tracked) + " needed";
    }
    return std::nullopt;
  }
  for (std::size_t k = 0; k < indices.size(); ++k) {
    out.points[indices[k]].pixel = pixels[k];
    out.points[indices[k]].valid = true;
  }
  out.visible = indices.size();
  out.pose = pose;
  out.state = PatchTrackState::kTracking;
  if (out.visible < m) {
    std::string hidden;
    for (const auto& p : out.points) {
      if (!p.valid) hidden += (hidden.empty() ? "" : ", ") + std::to_string(p.id);
    }
    out.reason = "patch " + hidden + " not seen";
  }
  return out;
}

void PatchTracker::remember(const PatchObservation& o, std::int64_t stamp_ns) {
  const double dt = last_stamp_ns_ > 0 ? (stamp_ns - last_stamp_ns_) * 1e-9 : 0.0;
  tracking_ = o.state == PatchTrackState::kTracking;
  for (std::size_t i = 0; i < layout_.size(); ++i) {
    const PatchPoint& p = o.points[i];
    if (!tracking_ || !p.valid) {
      last_[i].reset();
      velocity_[i].reset();
      continue;
    }
    // The image velocity only from two consecutive sightings, and only across a plausible gap.
    if (last_[i] && dt > 0 && dt < 0.5 && !o.searched_whole_image) {
      velocity_[i] = (p.pixel - *last_[i]) / dt;
    } else {
      velocity_[i] = Eigen::Vector2d::Zero();
    }
    last_[i] = p.pixel;
  }
  last_pose_ = tracking_ && o.pose ? std::optional<Eigen::Isometry3d>(o.pose->camera_from_flange)
                                   : std::nullopt;
  last_stamp_ns_ = stamp_ns;
}

}  // namespace vigor::marker_tracker
