#pragma once
// What the tracker experiments share: viewpoints of the mock-up, the start offset, pose errors,
// and the smooth synthetic camera trajectory of tracker_sequence. Ground truth lives here only.

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace vigor::experiments {

// A file of the source tree (deploy/models/ship_part.obj): under $VIGOR_SOURCE_DIR, else under
// the tree this program was built from.
std::string source_path(const std::string& relative);

// camera_from_object for a camera at `eye` looking at `target` (object frame, z up); `roll_rad`
// turns the camera about its viewing axis.
Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                          double roll_rad = 0);

// `truth` moved by exactly `mm` and `deg` (object-frame twist in a fixed, generic direction).
Eigen::Isometry3d offset_pose(const Eigen::Isometry3d& truth, double mm, double deg);

struct PoseError {
  double mm = 0, deg = 0;
};
PoseError pose_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth);

// A smooth camera path around the mock-up: distance to the part's centre swings between
// `min_distance` and `max_distance`, azimuth, elevation, aim point and roll vary as sums of
// incommensurate sines; the time axis is scaled so that the camera's peak linear speed is
// `max_speed` or its peak angular rate `max_rate` (whichever binds first) over `frames` frames.
struct TrajectorySpec {
  int frames = 500;
  double rate_hz = 25;
  double min_distance = 0.25, max_distance = 0.6;  // metres
  double max_speed = 0.2;                          // m/s
  double max_rate_deg = 15;                        // deg/s
};

struct Trajectory {
  std::vector<Eigen::Isometry3d> camera_from_object;
  double peak_speed = 0;     // m/s, reached
  double peak_rate_deg = 0;  // deg/s, reached
  double min_distance = 0, max_distance = 0;  // to the part's centre, reached
};

Trajectory make_trajectory(const TrajectorySpec& spec);

}  // namespace vigor::experiments
