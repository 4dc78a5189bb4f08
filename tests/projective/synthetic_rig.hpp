#pragma once
// A pinhole stereo rig and a rigid scene with known truth, for the projective tests: cameras
// K [R | t] looking at a point, scene points in a box, the effector's points near its centre.
#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "vigor/goal_transfer/goal_computation.hpp"
#include "vigor/projective/homogeneous.hpp"

namespace vigor::test {

inline projective::Matrix34 look_at_camera(const Eigen::Vector3d& centre,
                                           const Eigen::Vector3d& target, double focal_px = 1800) {
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;  // rows: the camera axes in the world
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  Eigen::Matrix3d K;
  K << focal_px, 0, 511.5, 0, focal_px, 383.5, 0, 0, 1;
  projective::Matrix34 Rt;
  Rt.leftCols<3>() = R;
  Rt.col(3) = -R * centre;
  return K * Rt;
}

struct SyntheticRig {
  projective::Matrix34 left, right;
};

// Two cameras 2 m from look_at, baseline apart, both fixating look_at (vergence), or with
// parallel optical axes (zero vergence: the epipoles at infinity).
inline SyntheticRig make_rig(double azimuth_rad, bool verging = true, double baseline = 0.4,
                             Eigen::Vector3d look_at = Eigen::Vector3d(0.5, 0, 0.2)) {
  const double elevation = 25 * M_PI / 180;
  const Eigen::Vector3d toward(std::cos(elevation) * std::cos(azimuth_rad),
                               std::cos(elevation) * std::sin(azimuth_rad), std::sin(elevation));
  const Eigen::Vector3d centre = look_at + 2.0 * toward;
  const Eigen::Vector3d side = toward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d cl = centre - side * baseline / 2, cr = centre + side * baseline / 2;
  SyntheticRig rig;
  rig.left = look_at_camera(cl, verging ? look_at : Eigen::Vector3d(look_at - side * baseline / 2));
  rig.right =
      look_at_camera(cr, verging ? look_at : Eigen::Vector3d(look_at + side * baseline / 2));
  return rig;
}

struct SyntheticScene {
  std::vector<Eigen::Vector3d> targets;   // workpiece frame = world at the reference
  std::vector<Eigen::Vector3d> effector;  // at the taught position, world
};

inline SyntheticScene make_scene(std::mt19937_64& rng, int target_count) {
  std::uniform_real_distribution<double> ux(0.3, 0.7), uy(-0.3, 0.3), uz(0.0, 0.3);
  SyntheticScene s;
  for (int i = 0; i < target_count; ++i) s.targets.emplace_back(ux(rng), uy(rng), uz(rng));
  s.effector = {{0.48, -0.05, 0.22}, {0.50, 0.06, 0.21}, {0.55, 0.03, 0.15}, {0.47, -0.02, 0.13}};
  return s;
}

inline Eigen::Vector2d image(const projective::Matrix34& P, const Eigen::Vector3d& X) {
  return projective::project(P, X.homogeneous());
}

// What the rig sees: targets moved by `workpiece` (world <- workpiece), the effector's points at
// `effector` (world), each pixel with Gaussian noise sigma_px.
inline goal_transfer::StereoObservation observe(const SyntheticRig& rig, const SyntheticScene& s,
                                                const Eigen::Isometry3d& workpiece,
                                                const std::vector<Eigen::Vector3d>& effector,
                                                double sigma_px, std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0, sigma_px);
  auto noisy = [&](Eigen::Vector2d p) {
    return Eigen::Vector2d(p.x() + noise(rng), p.y() + noise(rng));
  };
  goal_transfer::StereoObservation o;
  const projective::Matrix34* cams[2] = {&rig.left, &rig.right};
  for (std::size_t c = 0; c < 2; ++c) {
    for (std::size_t i = 0; i < s.targets.size(); ++i) {
      o.targets[c][static_cast<std::uint32_t>(i)] =
          noisy(image(*cams[c], workpiece * s.targets[i]));
    }
    for (std::size_t i = 0; i < effector.size(); ++i) {
      o.effector[c][static_cast<std::uint32_t>(i + 1)] = noisy(image(*cams[c], effector[i]));
    }
  }
  return o;
}

inline Eigen::Isometry3d rigid_motion(double x, double y, double yaw_deg) {
  // About the workpiece's middle, as a part set down a little elsewhere.
  const Eigen::Vector3d middle(0.5, 0, 0);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(middle + Eigen::Vector3d(x, y, 0));
  T.rotate(Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
  T.translate(-middle);
  return T;
}

}  // namespace vigor::test
