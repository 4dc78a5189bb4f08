#include "vigor/edge_tracker/intrinsics_prior_term.hpp"

namespace vigor::edge_tracker {

Eigen::Vector4d intrinsics_vector(const geometry::CameraIntrinsics& k) {
  return {k.fx, k.fy, k.cx, k.cy};
}

bool IntrinsicsPriorTerm::linearise(const Eigen::Isometry3d& /*camera_from_object*/,
                                    const geometry::CameraModel& camera, std::string& /*failure*/) {
  offset_ = prior_.mean - intrinsics_vector(camera.intrinsics());
  return true;
}

void IntrinsicsPriorTerm::add_to(NormalEquations<10>& equations, double pixel_variance) const {
  equations.C.bottomRightCorner<4, 4>() += pixel_variance * prior_.information;
  equations.O.tail<4>() += pixel_variance * (prior_.information * offset_);
}

}  // namespace vigor::edge_tracker
