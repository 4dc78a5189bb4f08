#include "vigor/ibvs_servo/stereo_ibvs_law.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <set>

#include "vigor/ibvs_servo/interaction_matrix.hpp"
#include "vigor/stereo/ideal_pixels.hpp"

namespace vigor::ibvs_servo {

CameraFeatures camera_features(const Eigen::Isometry3d& camera_from_base,
                               const geometry::CameraModel& model, const PixelMap& observed,
                               const PixelMap& goal) {
  const auto& k = model.intrinsics();
  auto ideal = [&](const Eigen::Vector2d& px) { return stereo::ideal_pixel(model, px); };
  CameraFeatures f;
  f.camera_from_base = camera_from_base;
  f.alpha_u = k.fx;
  f.alpha_v = k.fy;
  for (const auto& [id, px] : observed) f.observed[id] = ideal(px);
  for (const auto& [id, px] : goal) f.goal[id] = ideal(px);
  return f;
}

IbvsCommand compute_ibvs_command(const std::vector<CameraFeatures>& cameras,
                                 const std::map<std::uint32_t, Eigen::Vector3d>& points_in_base,
                                 const IbvsGains& gains) {
  IbvsCommand out;
  std::vector<Matrix26> blocks;
  std::vector<Eigen::Vector2d> errors;
  std::set<std::uint32_t> used;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const CameraFeatures& cam : cameras) {
    const Matrix6 W = screw_transform(cam.camera_from_base);
    for (const auto& [id, s] : cam.observed) {
      const auto goal = cam.goal.find(id);
      const auto point = points_in_base.find(id);
      if (goal == cam.goal.end() || point == points_in_base.end()) continue;
      const Eigen::Vector3d p = cam.camera_from_base * point->second;
      if (!(p.z() > 0)) continue;
      blocks.push_back(point_image_jacobian(p, cam.alpha_u, cam.alpha_v) * W);
      errors.push_back(goal->second - s);
      if (used.insert(id).second) centre += point->second;
    }
  }
  out.rows = 2 * blocks.size();
  out.patches_used = used.size();
  if (used.size() < gains.min_points) {
    out.refusal = std::to_string(used.size()) + " patches with a goal and a depth, " +
                  std::to_string(gains.min_points) + " needed";
    return out;
  }
  centre /= static_cast<double>(used.size());
  Eigen::MatrixXd J(static_cast<Eigen::Index>(out.rows), 6);
  Eigen::VectorXd e(static_cast<Eigen::Index>(out.rows));
  double sum2 = 0;
  for (std::size_t k = 0; k < blocks.size(); ++k) {
    J.middleRows<2>(static_cast<Eigen::Index>(2 * k)) = blocks[k];
    e.segment<2>(static_cast<Eigen::Index>(2 * k)) = errors[k];
    sum2 += errors[k].squaredNorm();
    out.error_max_px = std::max(out.error_max_px, errors[k].norm());
  }
  out.error_rms_px = std::sqrt(sum2 / static_cast<double>(blocks.size()));
  out.converged = out.error_rms_px < gains.converged_px;

  // (J^T J)^-1 J^T e, by the SVD: J has full column rank with 3 patches in general position.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const auto& sv = svd.singularValues();
  if (sv.size() < 6 || sv(5) < 1e-9 * sv(0)) {
    out.refusal = "the image Jacobian is rank deficient (patches aligned or too few rows)";
    return out;
  }
  const geometry::Vector6d direction = svd.solve(e);
  out.gain = gains.gain_near + (gains.gain_far - gains.gain_near) *
                                   (1.0 - std::exp(-out.error_rms_px / gains.error_knee_px));
  geometry::Vector6d screw = out.gain * direction;
  // The clamp, on the motion of the patches' centre: V_R + Omega_R x centre.
  const Eigen::Vector3d v_centre = screw.head<3>() + screw.tail<3>().cross(centre);
  double scale = 1.0;
  if (v_centre.norm() > gains.max_linear_m_s) scale = gains.max_linear_m_s / v_centre.norm();
  const double w = screw.tail<3>().norm();
  if (w * scale > gains.max_angular_rad_s) scale = gains.max_angular_rad_s / w;
  out.saturated = scale < 1.0;
  out.screw = screw * scale;
  return out;
}

}  // namespace vigor::ibvs_servo
