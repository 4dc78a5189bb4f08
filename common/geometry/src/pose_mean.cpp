#include "vigor/geometry/pose_mean.hpp"

#include <cmath>
#include <stdexcept>

#include "vigor/geometry/se3.hpp"

namespace vigor::geometry {

PoseSpread spread_about_mean(const std::vector<Eigen::Isometry3d>& poses) {
  if (poses.empty()) throw std::invalid_argument("spread_about_mean: no poses");
  const double n = static_cast<double>(poses.size());
  const Eigen::Matrix3d reference = poses.front().linear();
  Eigen::Vector3d mean_t = Eigen::Vector3d::Zero(), mean_w = Eigen::Vector3d::Zero();
  for (const auto& p : poses) {
    mean_t += p.translation() / n;
    mean_w += so3_log(p.linear() * reference.transpose()) / n;
  }
  double ss_t = 0, ss_w = 0;
  for (const auto& p : poses) {
    ss_t += (p.translation() - mean_t).squaredNorm();
    ss_w += (so3_log(p.linear() * reference.transpose()) - mean_w).squaredNorm();
  }
  PoseSpread s;
  s.mean.linear() = so3_exp(mean_w) * reference;
  s.mean.translation() = mean_t;
  s.rms_translation_m = std::sqrt(ss_t / n);
  s.rms_rotation_rad = std::sqrt(ss_w / n);
  return s;
}

}  // namespace vigor::geometry
