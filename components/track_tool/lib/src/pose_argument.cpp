#include "vigor/track_tool/pose_argument.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <vigor/geometry/se3.hpp>

namespace vigor::track_tool {
namespace {

// Splits on blanks and commas; `#` to the end of a line is a comment.
std::vector<std::string> split_numbers(std::istream& in) {
  std::vector<std::string> words;
  std::string line;
  while (std::getline(in, line)) {
    if (const auto hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    for (char& c : line) {
      if (c == ',' || c == ';' || c == '\t') c = ' ';
    }
    std::istringstream fields(line);
    for (std::string word; fields >> word;) words.push_back(word);
  }
  return words;
}

double parse_number(const std::string& word, const std::string& where) {
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(word, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != word.size() || !std::isfinite(value)) {
    throw std::runtime_error(where + ": expected a finite number, got '" + word + "'");
  }
  return value;
}

}  // namespace

Eigen::Isometry3d load_pose_matrix_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the pose file");
  const std::vector<std::string> words = split_numbers(in);
  if (words.size() != 16) {
    throw std::runtime_error(path + ": expected a 4x4 matrix camera_from_object (16 numbers, "
                             "row-major), got " + std::to_string(words.size()) + " numbers");
  }
  Eigen::Matrix4d m;
  for (int i = 0; i < 16; ++i) {
    m(i / 4, i % 4) = parse_number(words[i], path + ": number " + std::to_string(i + 1));
  }
  if (!m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-9)) {
    throw std::runtime_error(path + ": the last row must be 0 0 0 1");
  }
  const Eigen::Matrix3d r = m.topLeftCorner<3, 3>();
  if (!(r * r.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-5) || r.determinant() < 0) {
    throw std::runtime_error(path + ": the upper-left 3x3 block is not a rotation matrix "
                             "(orthonormal within 1e-5, determinant +1)");
  }
  // Re-orthonormalise: files written with few digits are rotations only approximately.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = svd.matrixU() * svd.matrixV().transpose();
  pose.translation() = m.topRightCorner<3, 1>();
  return pose;
}

Eigen::Isometry3d parse_pose_argument(const std::vector<std::string>& tokens) {
  if (tokens.size() == 1 && std::filesystem::is_regular_file(tokens[0])) {
    return load_pose_matrix_file(tokens[0]);
  }
  // Six numbers, given as six arguments or as one quoted string.
  std::string joined;
  for (const auto& t : tokens) joined += t + " ";
  std::istringstream in(joined);
  const std::vector<std::string> words = split_numbers(in);
  if (words.size() != 6) {
    if (tokens.size() == 1) {
      throw std::runtime_error("--init-pose: '" + tokens[0] + "' is neither a pose file (no such "
                               "file) nor six numbers 'tx ty tz rx ry rz'");
    }
    throw std::runtime_error("--init-pose: expected a 4x4 matrix file or six numbers "
                             "'tx ty tz rx ry rz' (m, rad), got " +
                             std::to_string(words.size()) + " values");
  }
  const char* names[] = {"tx", "ty", "tz", "rx", "ry", "rz"};
  double v[6];
  for (int i = 0; i < 6; ++i) v[i] = parse_number(words[i], std::string("--init-pose ") + names[i]);
  const Eigen::Vector3d t(v[0], v[1], v[2]), w(v[3], v[4], v[5]);
  if (t.z() <= 0) {
    throw std::runtime_error("--init-pose tz: the object must be in front of the camera (tz > 0), "
                             "got " + words[2]);
  }
  return geometry::from_translation_rotvec(t, w);
}

}  // namespace vigor::track_tool
