#pragma once
// A registered position in the images (paper §4.1): the patches' pixels in each camera when the
// operator sent TEACH, kept in a file so that a restarted servo has its goal again. The file
// names the rig calibration it was taught with (its hash): with another calibration the goal is
// refused, since the depths and screw transforms it is servoed with would no longer match.
//
//   cameras:
//     left:  {ids: [1, 2, 3, 4], pixels: [u1, v1, u2, v2, ...]}
//     right: {...}
//   calibration_hash: "..."
//   taught_at_ns: ...
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>

namespace vigor::ibvs_servo {

struct ImageGoal {
  std::map<std::string, std::map<std::uint32_t, Eigen::Vector2d>> cameras;  // camera -> id -> px
  std::string calibration_hash;
  std::int64_t taught_at_ns = 0;
};

// Throws std::runtime_error naming the file, line and key of the first problem.
ImageGoal load_image_goal(const std::string& path);
// Atomic (temporary file, fsync, rename). Throws if it cannot write.
void save_image_goal(const std::string& path, const ImageGoal& goal);

}  // namespace vigor::ibvs_servo
