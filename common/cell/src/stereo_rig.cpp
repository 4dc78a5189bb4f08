#include "vigor/cell/stereo_rig.hpp"

#include <cmath>
#include <stdexcept>

#include "vigor/runtime/parameters.hpp"

namespace vigor::cell {

namespace {
constexpr double kDeg = M_PI / 180.0;
}

void StereoRigParameters::declare(runtime::Parameters& p) {
  using runtime::Range;
  p.declare("rig.look_at", look_at, {0.5, 0.0, 0.2},
            "the point the rig looks at (its fixation point), base frame, m", 3, Range{-10, 10});
  p.declare("rig.distance", distance, 2.0, "from the rig's centre to rig.look_at, m",
            Range{0.3, 20});
  p.declare("rig.azimuth_deg", azimuth_deg, 0.0,
            "direction from rig.look_at to the rig, about the base z axis from +x, deg",
            Range{-360, 360});
  p.declare("rig.elevation_deg", elevation_deg, 25.0,
            "height of the rig above rig.look_at as an angle, deg", Range{-80, 80});
  p.declare("rig.baseline", baseline, 0.4, "distance between the two cameras, m",
            Range{0.01, 5});
  p.declare("rig.vergence_deg", vergence_deg, 11.42,
            "angle between the optical axes (11.42 with the defaults: they cross at rig.look_at; "
            "0: parallel)",
            Range{0, 90});
  p.declare("rig.image_size", image_size, {1024, 768}, "width height of both cameras, px", 2,
            Range{16, 16384});
  p.declare("rig.focal_px", focal_px, 1800.0, "focal length of both cameras, px",
            Range{10, 100000});
  p.declare("rig.principal_point", principal_point, {511.5, 383.5}, "cx cy, px", 2,
            Range{0, 16384});
  p.declare("rig.distortion", distortion, {0, 0},
            "radial distortion k1 k2 of both lenses (plumb_bob)", 2, Range{-1, 1});
  p.declare("rig.reflections", reflections, {0.62, 0.08, 0.012, 0.4, -0.18, 0.012},
            "specular glints on the workpiece that are not patches, x y z per glint, base frame, "
            "m (empty: none)");
  p.declare("rig.reflection_radius", reflection_radius, 0.006, "a glint's radius, m",
            Range{1e-4, 0.1});
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-6) throw std::invalid_argument("look_at: the camera looks vertically");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  base_from_camera.linear().col(0) = x;
  base_from_camera.linear().col(1) = y;
  base_from_camera.linear().col(2) = z;
  base_from_camera.translation() = eye;
  return base_from_camera;
}

std::vector<RigCamera> StereoRigParameters::cameras() const {
  const Eigen::Vector3d target(look_at[0], look_at[1], look_at[2]);
  const double az = azimuth_deg * kDeg, el = elevation_deg * kDeg;
  const Eigen::Vector3d centre =
      target + distance * Eigen::Vector3d(std::cos(el) * std::cos(az),
                                          std::cos(el) * std::sin(az), std::sin(el));
  const Eigen::Isometry3d rig = cell::look_at(centre, target);
  const Eigen::Vector3d x = rig.linear().col(0), z = rig.linear().col(2);
  const double half = 0.5 * baseline;
  // Parallel axes are the limit of a fixation point far away.
  const double fixation = vergence_deg > 1e-6 ? half / std::tan(0.5 * vergence_deg * kDeg) : 1e6;
  const Eigen::Vector3d fixation_point = centre + fixation * z;
  geometry::CameraIntrinsics k;
  k.width = static_cast<int>(image_size[0]);
  k.height = static_cast<int>(image_size[1]);
  k.fx = k.fy = focal_px;
  k.cx = principal_point[0];
  k.cy = principal_point[1];
  if (distortion[0] != 0 || distortion[1] != 0) {
    k.distortion_model = geometry::DistortionModel::kPlumbBob;
    k.distortion = {distortion[0], distortion[1], 0, 0, 0};
  }
  std::vector<RigCamera> out;
  out.push_back({"left", cell::look_at(centre - half * x, fixation_point), k});
  out.push_back({"right", cell::look_at(centre + half * x, fixation_point), k});
  return out;
}

std::vector<Eigen::Vector3d> StereoRigParameters::reflection_points() const {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i + 2 < reflections.size(); i += 3) {
    out.emplace_back(reflections[i], reflections[i + 1], reflections[i + 2]);
  }
  return out;
}

}  // namespace vigor::cell
