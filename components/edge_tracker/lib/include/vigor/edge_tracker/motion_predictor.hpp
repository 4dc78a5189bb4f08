#pragma once
// Constant-velocity prediction of the pose at a frame's time from the last two tracked frames. A
// camera that drops frames (a GigE stream that stalls for 120 ms, a frame lost on the wire) moves
// the image by several frames' worth between two images, beyond the edge search's range; the
// prediction brings the model back within it. The velocity is the camera-frame increment
// E_k E_{k-1}^-1 over the two frames' time difference, extrapolated on SE(3):
// E_pred = exp(log(E_k E_{k-1}^-1) (t - t_k) / (t_k - t_{k-1})) E_k.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>

namespace vigor::edge_tracker {

class MotionPredictor {
 public:
  // At most this many inter-frame motions ahead: beyond, a pause in the stream says nothing
  // about where the camera went (the robot may have stopped), and the pose is not moved.
  explicit MotionPredictor(double max_frames_ahead = 5) : max_frames_ahead_(max_frames_ahead) {}

  // A frame tracked at `stamp_ns` (frames out of order or with the same stamp are ignored).
  void observe(const Eigen::Isometry3d& camera_from_object, int64_t stamp_ns);
  // Forgets the velocity (after LOST or a re-initialisation).
  void reset();
  // The pose expected at `stamp_ns`, starting from `current`; `current` itself without two
  // observed frames or for a stamp that is not after the last one.
  Eigen::Isometry3d predict(const Eigen::Isometry3d& current, int64_t stamp_ns) const;
  // Whether predict() would move the pose for `stamp_ns`.
  bool can_predict(int64_t stamp_ns) const;

 private:
  struct Sample {
    Eigen::Isometry3d pose;
    int64_t stamp_ns;
  };
  double max_frames_ahead_;
  std::optional<Sample> previous_, last_;
};

}  // namespace vigor::edge_tracker
