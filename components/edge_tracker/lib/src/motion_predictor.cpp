#include "vigor/edge_tracker/motion_predictor.hpp"

#include <algorithm>

#include "vigor/geometry/se3.hpp"

namespace vigor::edge_tracker {

void MotionPredictor::observe(const Eigen::Isometry3d& camera_from_object, int64_t stamp_ns) {
  if (last_ && stamp_ns <= last_->stamp_ns) return;
  previous_ = last_;
  last_ = Sample{camera_from_object, stamp_ns};
}

void MotionPredictor::reset() {
  previous_.reset();
  last_.reset();
}

bool MotionPredictor::can_predict(int64_t stamp_ns) const {
  if (!previous_ || !last_ || stamp_ns <= last_->stamp_ns) return false;
  const double step = static_cast<double>(last_->stamp_ns - previous_->stamp_ns);
  return static_cast<double>(stamp_ns - last_->stamp_ns) / step <= max_frames_ahead_;
}

Eigen::Isometry3d MotionPredictor::predict(const Eigen::Isometry3d& current,
                                           int64_t stamp_ns) const {
  if (!can_predict(stamp_ns)) return current;
  const double step = static_cast<double>(last_->stamp_ns - previous_->stamp_ns);
  const double frames_ahead = static_cast<double>(stamp_ns - last_->stamp_ns) / step;
  const geometry::Vector6d increment = geometry::se3_log(last_->pose * previous_->pose.inverse());
  return geometry::se3_exp(increment * frames_ahead) * current;
}

}  // namespace vigor::edge_tracker
