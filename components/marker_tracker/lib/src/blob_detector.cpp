#include "vigor/marker_tracker/blob_detector.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace vigor::marker_tracker {

namespace {
constexpr int kGrow = 2;  // px the weighted window extends beyond the thresholded blob
constexpr int kRing = 2;  // px of background ring beyond that

// Mean grey level of the ring of `box` grown by kRing that is not in `inner` (both clipped).
double ring_mean(const cv::Mat& gray, const cv::Rect& inner, const cv::Rect& outer) {
  double sum = 0;
  int count = 0;
  for (int r = outer.y; r < outer.y + outer.height; ++r) {
    const auto* row = gray.ptr<std::uint8_t>(r);
    for (int c = outer.x; c < outer.x + outer.width; ++c) {
      if (inner.contains(cv::Point(c, r))) continue;
      sum += row[c];
      ++count;
    }
  }
  return count > 0 ? sum / count : 0.0;
}
}  // namespace

std::vector<Blob> detect_blobs(const cv::Mat& gray, const cv::Rect& roi_in,
                               const BlobOptions& options) {
  if (gray.type() != CV_8UC1) throw std::invalid_argument("detect_blobs: not a mono8 image");
  const cv::Rect image(0, 0, gray.cols, gray.rows);
  const cv::Rect roi = roi_in & image;
  std::vector<Blob> blobs;
  if (roi.empty()) return blobs;
  cv::Mat mask;
  cv::threshold(gray(roi), mask, options.threshold, 255, cv::THRESH_BINARY);
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  for (int label = 1; label < n; ++label) {
    const double area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (area < options.min_area || area > options.max_area) continue;
    const cv::Rect box(stats.at<int>(label, cv::CC_STAT_LEFT) + roi.x,
                       stats.at<int>(label, cv::CC_STAT_TOP) + roi.y,
                       stats.at<int>(label, cv::CC_STAT_WIDTH),
                       stats.at<int>(label, cv::CC_STAT_HEIGHT));
    // Shape from the thresholded pixels' second moments.
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
    for (int r = box.y; r < box.y + box.height; ++r) {
      const int* lrow = labels.ptr<int>(r - roi.y);
      for (int c = box.x; c < box.x + box.width; ++c) {
        if (lrow[c - roi.x] != label) continue;
        sx += c;
        sy += r;
        sxx += double(c) * c;
        syy += double(r) * r;
        sxy += double(c) * r;
      }
    }
    const double mx = sx / area, my = sy / area;
    const double cxx = sxx / area - mx * mx, cyy = syy / area - my * my, cxy = sxy / area - mx * my;
    const double mean = 0.5 * (cxx + cyy);
    const double diff = std::sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
    const double major = mean + diff, minor = std::max(mean - diff, 1e-3);
    const double elongation = std::sqrt(major / minor);
    if (elongation > options.max_elongation) continue;

    // Centre: grey levels above the background, weighted, over the blob grown by kGrow.
    const cv::Rect window = cv::Rect(box.x - kGrow, box.y - kGrow, box.width + 2 * kGrow,
                                     box.height + 2 * kGrow) &
                            image;
    const cv::Rect outer = cv::Rect(window.x - kRing, window.y - kRing, window.width + 2 * kRing,
                                    window.height + 2 * kRing) &
                           image;
    const double background = ring_mean(gray, window, outer);
    double w = 0, wx = 0, wy = 0, peak = 0;
    for (int r = window.y; r < window.y + window.height; ++r) {
      const auto* row = gray.ptr<std::uint8_t>(r);
      for (int c = window.x; c < window.x + window.width; ++c) {
        peak = std::max(peak, double(row[c]));
        const double v = row[c] - background;
        if (v <= 0) continue;
        w += v;
        wx += v * c;
        wy += v * r;
      }
    }
    if (w <= 0) continue;
    Blob b;
    b.centre = Eigen::Vector2d(wx / w, wy / w);
    if (!roi.contains(cv::Point(static_cast<int>(std::lround(b.centre.x())),
                                static_cast<int>(std::lround(b.centre.y()))))) {
      continue;
    }
    b.area = area;
    b.peak = peak;
    b.elongation = elongation;
    blobs.push_back(b);
  }
  return blobs;
}

}  // namespace vigor::marker_tracker
