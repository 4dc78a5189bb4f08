#pragma once
// The initial pose of `vigor track --init-pose`: a file with a 4x4 matrix camera_from_object
// (row-major, 16 numbers separated by blanks or commas, '#' starts a comment), or six numbers
// "tx ty tz rx ry rz" (metres, rotation vector in radians).

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace vigor::track_tool {

// Throws std::runtime_error naming the file (and the number at fault) or the argument.
Eigen::Isometry3d parse_pose_argument(const std::vector<std::string>& tokens);
Eigen::Isometry3d load_pose_matrix_file(const std::string& path);

}  // namespace vigor::track_tool
