#include "vigor/ibvs_servo/interaction_matrix.hpp"

#include "vigor/geometry/se3.hpp"

namespace vigor::ibvs_servo {

Matrix26 point_image_jacobian(const Eigen::Vector3d& p, double alpha_u, double alpha_v) {
  const double X = p.x(), Y = p.y(), Z = p.z();
  Matrix26 L;
  L << 1 / Z, 0, -X / (Z * Z), -X * Y / (Z * Z), 1 + X * X / (Z * Z), -Y / Z,  //
      0, 1 / Z, -Y / (Z * Z), -(1 + Y * Y / (Z * Z)), X * Y / (Z * Z), X / Z;
  L.row(0) *= alpha_u;
  L.row(1) *= alpha_v;
  return L;
}

Matrix6 screw_transform(const Eigen::Isometry3d& camera_from_base) {
  const Eigen::Matrix3d R = camera_from_base.rotation();
  const Eigen::Vector3d t = camera_from_base.translation();
  Matrix6 W = Matrix6::Zero();
  W.topLeftCorner<3, 3>() = R;
  W.topRightCorner<3, 3>() = -R * geometry::hat(Eigen::Vector3d(-R.transpose() * t));
  W.bottomRightCorner<3, 3>() = R;
  return W;
}

}  // namespace vigor::ibvs_servo
