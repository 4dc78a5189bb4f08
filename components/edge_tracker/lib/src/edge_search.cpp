#include "vigor/edge_tracker/edge_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "image_sampling.hpp"

namespace vigor::edge_tracker {

namespace {

// Limits that keep the per-search buffers on the stack (the parameters' declared ranges).
constexpr int kMaxRange = 100;
constexpr double kMaxSigma = 5.0;
constexpr int kMaxProfile = 2 * (kMaxRange + 16 + 1) + 1;

// A sampling window in fixed point (1/65536 px): its first sample and the steps along the
// normal and the tangent.
struct FixedPointLine {
  std::uint32_t x = 0, y = 0;
  std::int32_t normal_x = 0, normal_y = 0, tangent_x = 0, tangent_y = 0;
};

// profile[i] = scale * sum over the 2 width + 1 tangent samples of the bilinear grey level at
// line + i normal + j tangent (scale includes the 2^20 of the weights). The window must lie in
// [0, cols - 1) x [0, rows - 1). Width is a template argument when it is known (-1: runtime).
template <int kWidth>
void sample_fixed(const cv::Mat& gray, FixedPointLine line, int samples, int width, double scale,
                  double* profile) {
  const int taps = 2 * (kWidth >= 0 ? kWidth : width) + 1;
  const uchar* data = gray.data;
  const auto stride = static_cast<std::uint32_t>(gray.step);
  for (int i = 0; i < samples; ++i, line.x += line.normal_x, line.y += line.normal_y) {
    std::uint32_t x = line.x, y = line.y;
    std::int64_t sum = 0;
    for (int j = 0; j < taps; ++j, x += line.tangent_x, y += line.tangent_y) {
      const std::int32_t fx = (x >> 6) & 0x3FF, fy = (y >> 6) & 0x3FF;
      const uchar* r0 = data + (y >> 16) * stride + (x >> 16);
      const uchar* r1 = r0 + stride;
      const std::int32_t a = r0[0], b = r0[1], c = r1[0], d = r1[1];
      const std::int32_t top = (a << 10) + fx * (b - a);
      const std::int32_t bottom = (c << 10) + fx * (d - c);
      sum += (top << 10) + fy * (bottom - top);  // < 2^28 each
    }
    profile[i] = static_cast<double>(sum) * scale;
  }
}

}  // namespace

EdgeSearch::EdgeSearch(EdgeSearchConfig config) : config_(config) {
  if (config_.range_px < 1 || config_.range_px > kMaxRange || config_.max_hypotheses < 1 ||
      !(config_.smoothing_sigma_px > 0 && config_.smoothing_sigma_px <= kMaxSigma) ||
      config_.tangent_half_width < 0 || !(config_.gradient_threshold >= 0)) {
    throw std::invalid_argument(
        "EdgeSearch: 1 <= range_px <= 100, max_hypotheses >= 1, 0 < smoothing_sigma_px <= 5, "
        "tangent_half_width >= 0, gradient_threshold >= 0 expected");
  }
  // w_k proportional to k exp(-k^2 / 2 sigma^2), scaled so a unit-slope ramp gives exactly 1.
  const double sigma = config_.smoothing_sigma_px;
  kernel_half_ = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  reach_ = config_.range_px + kernel_half_ + 1;
  double norm = 0;
  for (int k = -kernel_half_; k <= kernel_half_; ++k) {
    const double w = k * std::exp(-0.5 * k * k / (sigma * sigma));
    kernel_.push_back(w);
    norm += w * k;
  }
  for (double& w : kernel_) w /= norm;
}

void EdgeSearch::sample_profile(const cv::Mat& gray, const Eigen::Vector2d& pixel,
                                const Eigen::Vector2d& normal, double* profile) const {
  const int reach = reach_;
  const int width = config_.tangent_half_width;
  const double nx = normal.x(), ny = normal.y();
  const double tx = ny, ty = -nx;  // the tangent
  const double count = 2 * width + 1;
  // Whole sampling window inside [0, cols - 1) x [0, rows - 1): bilinear reads need no clamping
  // (the tracker keeps its nodes far enough from the border for this to be the usual case).
  const double ex = std::abs(nx) * reach + std::abs(tx) * width;
  const double ey = std::abs(ny) * reach + std::abs(ty) * width;
  // (A hundredth of a pixel to spare for the rounding to fixed point below.)
  const bool inside = pixel.x() - ex >= 0.01 && pixel.x() + ex < gray.cols - 1.01 &&
                      pixel.y() - ey >= 0.01 && pixel.y() + ey < gray.rows - 1.01;
  if (!inside) {
    for (int i = -reach; i <= reach; ++i) {
      double sum = 0;
      for (int j = -width; j <= width; ++j) {
        sum += detail::bilinear(gray, pixel.x() + i * nx + j * tx, pixel.y() + i * ny + j * ty);
      }
      profile[i + reach] = sum / count;
    }
    return;
  }
  // Fixed point: positions in 1/65536 px (stepping along the normal drifts by at most
  // 2 * reach / 65536 px), interpolation weights in 1/1024 (errors ~1e-3 px, far below the
  // image noise), so the inner loop is 32-bit integer only.
  constexpr double kOne = 65536.0;
  const auto fixed_step = [](double v) { return static_cast<std::int32_t>(std::lround(v * kOne)); };
  FixedPointLine line;
  line.x = static_cast<std::uint32_t>((pixel.x() - reach * nx - width * tx) * kOne + 0.5);
  line.y = static_cast<std::uint32_t>((pixel.y() - reach * ny - width * ty) * kOne + 0.5);
  line.normal_x = fixed_step(nx);
  line.normal_y = fixed_step(ny);
  line.tangent_x = fixed_step(tx);
  line.tangent_y = fixed_step(ty);
  const double scale = 1.0 / (1024.0 * 1024.0 * count);
  switch (width) {  // the usual widths unrolled
    case 0:
      sample_fixed<0>(gray, line, 2 * reach + 1, width, scale, profile);
      break;
    case 1:
      sample_fixed<1>(gray, line, 2 * reach + 1, width, scale, profile);
      break;
    default:
      sample_fixed<-1>(gray, line, 2 * reach + 1, width, scale, profile);
  }
}

std::vector<EdgeHypothesis> EdgeSearch::search(const cv::Mat& gray, const Eigen::Vector2d& pixel,
                                               const Eigen::Vector2d& normal,
                                               int expected_polarity) const {
  std::vector<EdgeHypothesis> hypotheses;
  search_into(gray, pixel, normal, expected_polarity, hypotheses);
  return hypotheses;
}

void EdgeSearch::search_into(const cv::Mat& gray, const Eigen::Vector2d& pixel,
                             const Eigen::Vector2d& normal, int expected_polarity,
                             std::vector<EdgeHypothesis>& hypotheses) const {
  hypotheses.clear();
  const int range = config_.range_px;
  const int half = kernel_half_;
  const int reach = reach_;
  // Profile at offsets -(range + half + 1) .. range + half + 1 along the normal.
  std::array<double, kMaxProfile> profile;
  sample_profile(gray, pixel, normal, profile.data());
  // Smoothed derivative at offsets -(range + 1) .. range + 1.
  std::array<double, kMaxProfile> derivative;
  // The kernel is odd (w_-k = -w_k, w_0 = 0): sum_k w_k (p[i + k] - p[i - k]), k = 1..half.
  const double* odd_kernel = kernel_.data() + half;
  for (int i = -(range + 1); i <= range + 1; ++i) {
    double d = 0;
    const double* p = profile.data() + i + reach;
    for (int k = 1; k <= half; ++k) d += odd_kernel[k] * (p[k] - p[-k]);
    derivative[i + range + 1] = d;
  }

  // Local maxima of |derivative| above the threshold (of the expected sign), strongest first.
  struct Peak {
    int i;
    double magnitude;
  };
  std::array<Peak, kMaxProfile> peaks;
  int count = 0;
  for (int i = -range; i <= range; ++i) {
    const double left = std::abs(derivative[i + range]);
    const double centre = std::abs(derivative[i + range + 1]);
    const double right = std::abs(derivative[i + range + 2]);
    if (centre < config_.gradient_threshold || centre < left || centre <= right) continue;
    const int polarity = derivative[i + range + 1] >= 0 ? +1 : -1;
    if (expected_polarity != 0 && polarity != expected_polarity) continue;
    peaks[count++] = {i, centre};
  }
  const int kept = std::min(count, config_.max_hypotheses);
  std::partial_sort(peaks.begin(), peaks.begin() + kept, peaks.begin() + count,
                    [](const Peak& a, const Peak& b) { return a.magnitude > b.magnitude; });
  for (int k = 0; k < kept; ++k) {
    const int i = peaks[k].i;
    const double left = std::abs(derivative[i + range]);
    const double centre = peaks[k].magnitude;
    const double right = std::abs(derivative[i + range + 2]);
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
    hypotheses.push_back({i + delta, derivative[i + range + 1]});
  }
}

}  // namespace vigor::edge_tracker
