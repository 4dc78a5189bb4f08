#include "vigor/edge_tracker/edge_term.hpp"

#include <algorithm>
#include <cmath>
#include <vigor/edge_tracker/motion_field.hpp>
#include <vigor/edge_tracker/robust_weights.hpp>

namespace vigor::edge_tracker {

template <int N>
EdgeTerm<N>::EdgeTerm(const std::vector<Measurement>& measurements, RobustWeighting weighting)
    : measurements_(measurements),
      weighting_(weighting),
      rows_(measurements.size()),
      chosen_(measurements.size(), -1),
      residuals_(measurements.size(), 0.0),
      weights_(measurements.size(), 0.0) {
  active_.reserve(measurements.size());
}

template <int N>
bool EdgeTerm<N>::linearise_one(size_t i, const Eigen::Isometry3d& camera_from_object,
                                const geometry::CameraModel& camera) {
  const Measurement& m = measurements_[i];
  if (m.hypotheses.empty()) return false;
  NodeProjection p;
  if (!project_node(camera, camera_from_object, m.node.point_object, m.node.direction_object, p)) {
    return false;
  }
  rows_[i].template head<6>() = p.row;
  if constexpr (N == 10) {
    rows_[i].template tail<4>() = intrinsics_row(camera.intrinsics(), p.pixel, p.normal);
  }
  // Hypothesis h found the image edge at m_h = p_0 + d_h n_0 (on the sampling-time normal);
  // its distance to the model edge at the current pose, along that edge's normal.
  int chosen = -1;
  double best = 0;
  for (size_t h = 0; h < m.hypotheses.size(); ++h) {
    const Eigen::Vector2d found = m.node.pixel + m.hypotheses[h].offset * m.node.normal;
    const double d = p.normal.dot(found - p.pixel);
    if (chosen < 0 || std::abs(d) < std::abs(best)) {
      best = d;
      chosen = static_cast<int>(h);
    }
  }
  chosen_[i] = chosen;
  residuals_[i] = best;
  return true;
}

template <int N>
bool EdgeTerm<N>::linearise(const Eigen::Isometry3d& camera_from_object,
                            const geometry::CameraModel& camera, std::string& failure) {
  active_.clear();
  for (size_t i = 0; i < measurements_.size(); ++i) {
    if (linearise_one(i, camera_from_object, camera)) {
      active_.push_back(residuals_[i]);
    } else {
      chosen_[i] = -1;
      residuals_[i] = 0.0;
    }
  }
  if (static_cast<int>(active_.size()) <= N) {
    failure = "only " + std::to_string(active_.size()) +
              " nodes with an edge found (need more than " + std::to_string(N) + ")";
    return false;
  }
  const double floor = std::max(weighting_.min_sigma_px, weighting_.initial_min_sigma_px *
                                                             std::ldexp(1.0, -linearisations_++));
  sigma_px_ = robust_sigma_in_place(active_, floor);
  const double c = weighting_.tukey_c * sigma_px_;
  for (size_t i = 0; i < measurements_.size(); ++i) {
    weights_[i] = chosen_[i] < 0 ? 0.0 : tukey_weight(residuals_[i], c);
  }
  return true;
}

template <int N>
void EdgeTerm<N>::add_to(NormalEquations<N>& equations, double pixel_variance) const {
  // 1 for the reference camera (exactly: x / x), so its rows enter as printed.
  const double scale = pixel_variance / (sigma_px_ * sigma_px_);
  for (size_t i = 0; i < measurements_.size(); ++i) {
    if (chosen_[i] < 0) continue;
    const double r = residuals_[i];
    const double w = scale * weights_[i];
    equations.C.noalias() += (w * rows_[i].transpose()) * rows_[i];  // eq. 10
    equations.O.noalias() += (w * r) * rows_[i].transpose();         // eq. 9
    equations.weight_sum += weights_[i];
    equations.weighted_square_sum += w * r * r;
  }
}

template class EdgeTerm<6>;
template class EdgeTerm<10>;

}  // namespace vigor::edge_tracker
