#include "target_reading.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace vigor::stereo::detail {
namespace {

using coded_target::kSectors;

constexpr double kGapRadii[] = {1.4, 1.6};          // where the gap's level is taken
constexpr double kWhiteRadii[] = {0.0, 0.3, 0.5};   // where the disk's
constexpr double kWindow = 1.5;                     // the centroid's window, radii
constexpr double kRingRadii[] = {2.25, 2.5, 2.75};  // inside the code ring [2, 3]
constexpr double kBackingRadius = 3.25;             // inside the dark backing [3, 3.5]
constexpr int kRingSamples = 128;                   // round the ring: 16 per sector
constexpr int kPerSector = kRingSamples / kSectors;
constexpr double kMaxBrightBacking = 0.1;  // fraction of backing samples allowed bright

double median(std::vector<double> v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Samples on the circle of rho radii, `count` of them; nullopt if one leaves the image.
std::optional<std::vector<double>> circle(const cv::Mat& g, const TargetEllipse& e, double rho,
                                          int count) {
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const auto v = sample(g, e.at(rho, 2 * M_PI * i / count));
    if (!v) return std::nullopt;
    out.push_back(*v);
  }
  return out;
}

// Weighted centroid and covariance of I - dark over the ellipse scaled by kWindow.
std::optional<TargetEllipse> weighted_disk(const cv::Mat& g, const TargetEllipse& e, double dark,
                                           double min_weight) {
  const Eigen::Matrix2d M = e.A * e.A.transpose();
  const double hx = kWindow * std::sqrt(M(0, 0)), hy = kWindow * std::sqrt(M(1, 1));
  const int x0 = static_cast<int>(std::floor(e.c.x() - hx)),
            x1 = static_cast<int>(std::ceil(e.c.x() + hx));
  const int y0 = static_cast<int>(std::floor(e.c.y() - hy)),
            y1 = static_cast<int>(std::ceil(e.c.y() + hy));
  if (x0 < 0 || y0 < 0 || x1 >= g.cols || y1 >= g.rows) return std::nullopt;
  const Eigen::Matrix2d inverse = e.A.inverse();
  double w = 0;
  Eigen::Vector2d first = Eigen::Vector2d::Zero();
  Eigen::Matrix2d second = Eigen::Matrix2d::Zero();
  for (int y = y0; y <= y1; ++y) {
    const auto* row = g.ptr<std::uint8_t>(y);
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d d(x - e.c.x(), y - e.c.y());
      if ((inverse * d).squaredNorm() > kWindow * kWindow) continue;
      // Not clipped at zero: the gap's noise then averages out instead of adding weight.
      const double v = row[x] - dark;
      w += v;
      first += v * d;
      second += v * d * d.transpose();
    }
  }
  if (w < min_weight) return std::nullopt;
  const Eigen::Vector2d shift = first / w;
  // The pixel's own extent adds 1/12 px^2 to each variance of the area-sampled disk.
  const Eigen::Matrix2d covariance =
      second / w - shift * shift.transpose() - Eigen::Matrix2d::Identity() / 12.0;
  return TargetEllipse::from_covariance(e.c + shift, covariance);
}

// Centre of an ellipse through the disk's edge (the midway level) along 64 rays.
std::optional<Eigen::Vector2d> fitted_centre(const cv::Mat& g, const TargetEllipse& e, double mid) {
  std::vector<cv::Point2f> edge;
  for (int i = 0; i < 64; ++i) {
    const double t = 2 * M_PI * i / 64;
    const double step = 0.25 / (e.A * Eigen::Vector2d(std::cos(t), std::sin(t))).norm();  // 1/4 px
    std::optional<double> previous = sample(g, e.at(0.5, t));
    for (double rho = 0.5 + step; previous && rho <= 1.5; rho += step) {
      const auto v = sample(g, e.at(rho, t));
      if (!v) break;
      if (*previous >= mid && *v < mid) {
        const double f = (*previous - mid) / (*previous - *v);
        const Eigen::Vector2d p = e.at(rho - step + f * step, t);
        edge.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
        break;
      }
      previous = v;
    }
  }
  if (edge.size() < 32) return std::nullopt;
  const cv::RotatedRect fit = cv::fitEllipseDirect(edge);
  return Eigen::Vector2d(fit.center.x, fit.center.y);
}

}  // namespace

Eigen::Vector2d TargetEllipse::at(double rho, double t) const {
  return c + rho * (A * Eigen::Vector2d(std::cos(t), std::sin(t)));
}

std::optional<TargetEllipse> TargetEllipse::from_covariance(const Eigen::Vector2d& c,
                                                            const Eigen::Matrix2d& covariance) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(covariance);
  if (eigen.info() != Eigen::Success || !(eigen.eigenvalues().minCoeff() > 1e-6))
    return std::nullopt;
  TargetEllipse e;
  e.c = c;
  // A = 2 C^(1/2): symmetric, so it keeps the image's orientation (the code's reading direction).
  e.A = 2 * eigen.eigenvectors() * eigen.eigenvalues().cwiseSqrt().asDiagonal() *
        eigen.eigenvectors().transpose();
  return e;
}

std::optional<double> sample(const cv::Mat& g, const Eigen::Vector2d& p) {
  if (!(p.x() >= 0 && p.y() >= 0 && p.x() <= g.cols - 1 && p.y() <= g.rows - 1))
    return std::nullopt;
  const int x = std::min(static_cast<int>(p.x()), g.cols - 2),
            y = std::min(static_cast<int>(p.y()), g.rows - 2);
  const double fx = p.x() - x, fy = p.y() - y;
  const auto* r0 = g.ptr<std::uint8_t>(y);
  const auto* r1 = g.ptr<std::uint8_t>(y + 1);
  return (1 - fy) * ((1 - fx) * r0[x] + fx * r0[x + 1]) + fy * ((1 - fx) * r1[x] + fx * r1[x + 1]);
}

std::optional<DiskMeasurement> measure_disk(const cv::Mat& g, const TargetEllipse& initial,
                                            const TargetDetectorOptions& options) {
  DiskMeasurement m;
  m.ellipse = initial;
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<double> gap, inside;
    for (double rho : kGapRadii) {
      const auto s = circle(g, m.ellipse, rho, 32);
      if (!s) return std::nullopt;
      gap.insert(gap.end(), s->begin(), s->end());
    }
    for (double rho : kWhiteRadii) {
      const auto s = circle(g, m.ellipse, rho, rho == 0 ? 1 : 16);
      if (!s) return std::nullopt;
      inside.insert(inside.end(), s->begin(), s->end());
    }
    m.dark = median(gap);
    m.white = median(inside);
    const double contrast = m.white - m.dark;
    if (contrast < options.min_contrast) return std::nullopt;
    // One print of white: a disk that is not uniform has something on it (a glint) that would
    // pull its centroid.
    const auto [lo, hi] = std::minmax_element(inside.begin(), inside.end());
    if (*hi - *lo > 0.5 * contrast) return std::nullopt;
    // All of the gap dark: anything else (a bright sector of the code, a neighbour) means this
    // is no centre disk, or not one seen whole.
    const double mid = 0.5 * (m.white + m.dark);
    if (*std::max_element(gap.begin(), gap.end()) >= mid) return std::nullopt;
    if (pass == 2) break;  // the levels of the final ellipse are checked; the ellipse is final
    const double area = M_PI * std::abs(m.ellipse.A.determinant());
    const auto refined = weighted_disk(g, m.ellipse, m.dark, 0.5 * contrast * area);
    if (!refined) return std::nullopt;
    // A disk measured at a very different size is not the island the candidate was.
    const double ratio = std::abs(refined->A.determinant()) / std::abs(m.ellipse.A.determinant());
    if (!(ratio > 0.5 && ratio < 2)) return std::nullopt;
    m.ellipse = *refined;
  }
  if (options.centre == TargetCentre::kEllipseFit) {
    const auto c = fitted_centre(g, m.ellipse, 0.5 * (m.white + m.dark));
    if (!c) return std::nullopt;
    m.ellipse.c = *c;
  }
  return m;
}

std::optional<CodeReading> read_code(const cv::Mat& g, const DiskMeasurement& disk,
                                     const TargetDetectorOptions& options) {
  const double contrast = disk.white - disk.dark, mid = 0.5 * (disk.white + disk.dark);
  // Decreasing image angle (x right, y down) is counter-clockwise as the camera sees it, which is
  // counter-clockwise about the normal of a target that faces the camera: the code's order.
  std::array<double, kRingSamples> ring{};
  for (int j = 0; j < kRingSamples; ++j) {
    double sum = 0;
    for (double rho : kRingRadii) {
      const auto v = sample(g, disk.ellipse.at(rho, -2 * M_PI * j / kRingSamples));
      if (!v) return std::nullopt;
      sum += *v;
    }
    ring[static_cast<std::size_t>(j)] = sum / std::size(kRingRadii);
  }
  // Each sector's mean over its middle half, for a sector boundary at sample `phase`.
  auto sectors = [&](int phase) {
    std::array<double, kSectors> m{};
    for (int k = 0; k < kSectors; ++k) {
      double sum = 0;
      for (int j = kPerSector / 4; j < 3 * kPerSector / 4; ++j) {
        sum += ring[static_cast<std::size_t>((phase + k * kPerSector + j) % kRingSamples)];
      }
      m[static_cast<std::size_t>(k)] = sum / (kPerSector / 2);
    }
    return m;
  };
  int best_phase = 0;
  double best_score = -1;
  for (int phase = 0; phase < kPerSector; ++phase) {
    double score = 0;
    for (double m : sectors(phase)) score += std::abs(m - mid);
    if (score > best_score) {
      best_score = score;
      best_phase = phase;
    }
  }
  CodeReading reading;
  reading.bit_margin = 0.5;
  const auto m = sectors(best_phase);
  for (int k = 0; k < kSectors; ++k) {
    const double margin = std::abs(m[static_cast<std::size_t>(k)] - mid) / contrast;
    if (margin < options.min_bit_margin) return std::nullopt;  // neither bright nor dark
    // Brighter than the white print or darker than the black one: not printed (a glint, dirt),
    // and it could have turned a sector over.
    if (margin > 0.5 + options.min_bit_margin) return std::nullopt;
    reading.bit_margin = std::min(reading.bit_margin, margin);
    if (m[static_cast<std::size_t>(k)] > mid) reading.code |= static_cast<TargetCode>(1u << k);
  }
  // The dark backing round the code: a code ring is not part of a larger bright pattern.
  const auto backing = circle(g, disk.ellipse, kBackingRadius, 64);
  if (!backing) return std::nullopt;
  const auto bright =
      std::count_if(backing->begin(), backing->end(), [&](double v) { return v >= mid; });
  if (bright > kMaxBrightBacking * static_cast<double>(backing->size())) return std::nullopt;
  return reading;
}

}  // namespace vigor::stereo::detail
