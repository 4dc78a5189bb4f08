#include "vigor/tracking/edge_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "image_sampling.hpp"

namespace vigor::tracking {

EdgeSearch::EdgeSearch(EdgeSearchConfig config) : config_(config) {
  if (config_.range_px < 1 || config_.max_hypotheses < 1 || !(config_.smoothing_sigma_px > 0) ||
      config_.tangent_half_width < 0 || !(config_.gradient_threshold >= 0)) {
    throw std::invalid_argument(
        "EdgeSearch: range_px >= 1, max_hypotheses >= 1, smoothing_sigma_px > 0, "
        "tangent_half_width >= 0, gradient_threshold >= 0 expected");
  }
  // w_k proportional to k exp(-k^2 / 2 sigma^2), scaled so a unit-slope ramp gives exactly 1.
  const double sigma = config_.smoothing_sigma_px;
  kernel_half_ = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  double norm = 0;
  for (int k = -kernel_half_; k <= kernel_half_; ++k) {
    const double w = k * std::exp(-0.5 * k * k / (sigma * sigma));
    kernel_.push_back(w);
    norm += w * k;
  }
  for (double& w : kernel_) w /= norm;
}

std::vector<EdgeHypothesis> EdgeSearch::search(const cv::Mat& gray, const Eigen::Vector2d& pixel,
                                               const Eigen::Vector2d& normal,
                                               int expected_polarity) const {
  const int range = config_.range_px;
  const int half = kernel_half_;
  // Profile at offsets -(range + half + 1) .. range + half + 1 along the normal.
  const int reach = range + half + 1;
  const Eigen::Vector2d tangent(normal.y(), -normal.x());
  std::vector<double> profile(2 * reach + 1);
  const int width = config_.tangent_half_width;
  for (int i = -reach; i <= reach; ++i) {
    double sum = 0;
    for (int j = -width; j <= width; ++j) {
      const Eigen::Vector2d p = pixel + i * normal + j * tangent;
      sum += detail::bilinear(gray, p.x(), p.y());
    }
    profile[i + reach] = sum / (2 * width + 1);
  }
  // Smoothed derivative at offsets -(range + 1) .. range + 1.
  std::vector<double> derivative(2 * (range + 1) + 1);
  for (int i = -(range + 1); i <= range + 1; ++i) {
    double d = 0;
    for (int k = -half; k <= half; ++k) d += kernel_[k + half] * profile[i + k + reach];
    derivative[i + range + 1] = d;
  }

  std::vector<EdgeHypothesis> hypotheses;
  for (int i = -range; i <= range; ++i) {
    const double left = std::abs(derivative[i + range]);
    const double centre = std::abs(derivative[i + range + 1]);
    const double right = std::abs(derivative[i + range + 2]);
    if (centre < config_.gradient_threshold || centre < left || centre <= right) continue;
    const double signed_centre = derivative[i + range + 1];
    const int polarity = signed_centre >= 0 ? +1 : -1;
    if (expected_polarity != 0 && polarity != expected_polarity) continue;
    // Sub-pixel peak: a Gaussian through the three values (a parabola in their logarithms) is
    // exact for a blurred step edge; a plain parabola if a neighbour is zero.
    double delta = 0;
    if (left > 0 && right > 0) {
      const double la = std::log(left), lb = std::log(centre), lc = std::log(right);
      const double curvature = la - 2 * lb + lc;
      if (curvature < 0) delta = 0.5 * (la - lc) / curvature;
    } else {
      const double curvature = left - 2 * centre + right;
      if (curvature < 0) delta = 0.5 * (left - right) / curvature;
    }
    delta = std::clamp(delta, -0.5, 0.5);
    hypotheses.push_back({i + delta, signed_centre});
  }
  std::sort(hypotheses.begin(), hypotheses.end(), [](const auto& a, const auto& b) {
    return std::abs(a.gradient) > std::abs(b.gradient);
  });
  if (static_cast<int>(hypotheses.size()) > config_.max_hypotheses) {
    hypotheses.resize(config_.max_hypotheses);
  }
  return hypotheses;
}

}  // namespace vigor::tracking
