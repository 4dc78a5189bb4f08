#pragma once
// The edge nodes of one camera as a measurement term (§2.2-2.3, eqs. 7-10). Per node at the
// current estimate E_k: its pixel p_k, its projected edge normal n_k and the row
// a = (L_1 . n_k, ..., L_6 . n_k) (eqs. 7-8; then the four intrinsics columns of §2.6 when
// N = 10). Each hypothesis was found once, on the normal n_0 from the node's pixel p_0 at the
// sampling pose, at m = p_0 + d n_0; its distance is d_k = n_k . (m - p_k) (the paper's d,
// measured from the current model edge; at k = 0 it is d itself). The hypothesis nearest the
// model edge is used. Weights are Tukey's (c = tukey_c sigma, sigma = 1.4826 MAD of the
// residuals, floored at min_sigma_px), recomputed at every linearisation (IRLS).

#include <vector>
#include <vigor/edge_tracker/edge_search.hpp>
#include <vigor/edge_tracker/measurement_term.hpp>
#include <vigor/edge_tracker/tracking_node.hpp>

namespace vigor::edge_tracker {

// A node and what the 1-D search found along its normal.
struct Measurement {
  TrackingNode node;
  std::vector<EdgeHypothesis> hypotheses;
};

struct RobustWeighting {
  double min_sigma_px;  // floor of the robust scale
  double tukey_c;       // in units of sigma
  // The floor of the first linearisation, halved at each next one down to min_sigma_px (0: no
  // annealing). When the image moved along some edges only (a pan: the edges along the motion
  // show no residual) those edges make the median residual small, and at the plain floor every
  // node on the moving edges would be an outlier: the motion would go unseen.
  double initial_min_sigma_px = 0;
};

template <int N>
class EdgeTerm final : public MeasurementTerm<N> {
 public:
  using Row = Eigen::Matrix<double, 1, N>;

  // `measurements` must outlive the term.
  EdgeTerm(const std::vector<Measurement>& measurements, RobustWeighting weighting);

  void begin_solve() override { linearisations_ = 0; }  // the scale's annealing starts again
  // Fails when N or fewer nodes have a usable hypothesis.
  bool linearise(const Eigen::Isometry3d& camera_from_object, const geometry::CameraModel& camera,
                 std::string& failure) override;
  double robust_scale_px() const override { return sigma_px_; }
  void add_to(NormalEquations<N>& equations, double pixel_variance) const override;

  // Per measurement, at the last linearisation: the hypothesis used (-1 if none), its residual
  // (px; 0 if none) and its Tukey weight (0 if none; of the last successful linearisation).
  const std::vector<int>& chosen() const { return chosen_; }
  const std::vector<double>& residuals() const { return residuals_; }
  const std::vector<double>& weights() const { return weights_; }

 private:
  bool linearise_one(size_t i, const Eigen::Isometry3d& camera_from_object,
                     const geometry::CameraModel& camera);

  const std::vector<Measurement>& measurements_;
  RobustWeighting weighting_;
  std::vector<Row> rows_;
  std::vector<int> chosen_;
  std::vector<double> residuals_, weights_;
  std::vector<double> active_;  // residuals of the usable nodes (scratch of the scale)
  double sigma_px_ = 0;
  int linearisations_ = 0;
};

extern template class EdgeTerm<6>;
extern template class EdgeTerm<10>;

}  // namespace vigor::edge_tracker
