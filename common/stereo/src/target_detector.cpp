#include "vigor/stereo/target_detector.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "target_reading.hpp"

namespace vigor::stereo {
namespace {

// Step 1: the islands that may be centre disks, as the ellipses of their weighted moments.
std::vector<detail::TargetEllipse> candidates(const cv::Mat& gray, const TargetDetectorOptions& o) {
  cv::Mat smooth, darkest, brightest, lift, limit, mask, labels, stats, centroids;
  // The dark level: the least of the smoothed image (the least of the raw one would be the
  // deepest noise) within a window that reaches the gap from anywhere on the largest disk.
  // Compared with it, the raw image: smoothing it too would fill the far side's gap of an
  // oblique target (two or three pixels) and join the disk to its code ring.
  cv::blur(gray, smooth, cv::Size(3, 3));
  const int reach = static_cast<int>(std::ceil(o.max_radius_px)) + 2;
  const cv::Mat window =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * reach + 1, 2 * reach + 1));
  cv::erode(smooth, darkest, window);
  cv::dilate(smooth, brightest, window);
  cv::subtract(gray, darkest, lift);
  // Bright: above the dark level by half the least contrast, and by a fifth of the window's
  // range. The window of a small target reaches past it, where something may be darker than
  // the target's black print (table clutter is); the gap, by a few grey levels above that dark,
  // must stay dark, and the disk of a target on a dim face beside a bright one (a third of the
  // range above its black) bright.
  cv::Mat range;
  cv::subtract(brightest, darkest, range);
  range.convertTo(limit, CV_8U, 0.2);
  limit = cv::max(limit, 0.5 * o.min_contrast);
  cv::compare(lift, limit, mask, cv::CMP_GT);
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  const double min_area = std::max(3.0, 0.6 * M_PI * o.min_radius_px * o.min_radius_px);
  const double max_area = 1.5 * M_PI * o.max_radius_px * o.max_radius_px;
  const int max_extent = static_cast<int>(2 * o.max_radius_px) + 4;
  std::vector<detail::TargetEllipse> out;
  for (int label = 1; label < n; ++label) {
    const int area = stats.at<int>(label, cv::CC_STAT_AREA);
    const int w = stats.at<int>(label, cv::CC_STAT_WIDTH),
              h = stats.at<int>(label, cv::CC_STAT_HEIGHT);
    if (area < min_area || area > max_area || w > max_extent || h > max_extent) continue;
    const int x0 = stats.at<int>(label, cv::CC_STAT_LEFT),
              y0 = stats.at<int>(label, cv::CC_STAT_TOP);
    // The island is the disk grown by the smoothing and the low threshold: its own moments
    // would overstate the disk by a pixel or more, too much for the narrow gap of an oblique
    // target. Its pixels weighted by their height above the local dark level are the disk.
    double weight = 0;
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d outer = Eigen::Matrix2d::Zero();
    for (int y = y0; y < y0 + h; ++y) {
      const int* row = labels.ptr<int>(y);
      const auto* grey = gray.ptr<std::uint8_t>(y);
      const auto* dark = darkest.ptr<std::uint8_t>(y);
      for (int x = x0; x < x0 + w; ++x) {
        if (row[x] != label || grey[x] <= dark[x]) continue;
        const double v = grey[x] - dark[x];
        const Eigen::Vector2d p(x, y);
        weight += v;
        sum += v * p;
        outer += v * p * p.transpose();
      }
    }
    if (weight <= 0) continue;
    const Eigen::Vector2d c = sum / weight;
    const Eigen::Matrix2d covariance =
        outer / weight - c * c.transpose() - Eigen::Matrix2d::Identity() / 12.0;
    const auto e = detail::TargetEllipse::from_covariance(c, covariance);
    if (!e) continue;
    const Eigen::Vector2d axes = (e->A * e->A.transpose()).eigenvalues().real().cwiseSqrt();
    const double major = axes.maxCoeff(), minor = axes.minCoeff();
    if (minor < o.min_radius_px || major > o.max_radius_px || major > o.max_elongation * minor) {
      continue;
    }
    // The island holds the disk and its blurred rim, about one pixel more all round.
    const double fill = area / (M_PI * (major + 1) * (minor + 1));
    if (fill < 0.6 || fill > 1.4) continue;
    out.push_back(*e);
  }
  return out;
}

}  // namespace

std::vector<DetectedTarget> detect_coded_targets(const cv::Mat& mono8,
                                                 const TargetDetectorOptions& options) {
  if (mono8.type() != CV_8UC1) {
    throw std::invalid_argument("detect_coded_targets: not a mono8 image");
  }
  std::vector<DetectedTarget> found;
  for (const auto& candidate : candidates(mono8, options)) {
    const auto disk = detail::measure_disk(mono8, candidate, options);
    if (!disk) continue;
    const auto reading = detail::read_code(mono8, *disk, options);
    if (!reading) continue;
    const auto id = code_id(reading->code);
    if (!id) continue;
    DetectedTarget t;
    t.id = *id;
    t.code = canonical_code(reading->code);
    t.centre = disk->ellipse.c;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> shape(disk->ellipse.A *
                                                               disk->ellipse.A.transpose());
    t.semi_major = std::sqrt(shape.eigenvalues()(1));
    t.semi_minor = std::sqrt(shape.eigenvalues()(0));
    t.angle = std::atan2(shape.eigenvectors()(1, 1), shape.eigenvectors()(0, 1));
    t.contrast = disk->white - disk->dark;
    t.bit_margin = reading->bit_margin;
    found.push_back(t);
  }
  // One code, one target: seen twice, neither can be trusted.
  std::map<int, int> seen;
  for (const auto& t : found) ++seen[t.id];
  std::erase_if(found, [&](const DetectedTarget& t) { return seen[t.id] > 1; });
  return found;
}

}  // namespace vigor::stereo
