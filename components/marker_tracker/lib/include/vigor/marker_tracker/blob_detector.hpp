#pragma once
// Bright blobs (the reflective control patches, and whatever else shines) with sub-pixel
// centres: a threshold finds each blob, then its centre is the intensity-weighted centroid of
// the grey levels above the local background (the mean of a ring around the blob) over the blob
// grown by two pixels, so that the anti-aliased rim counts and the sensor noise of the
// background does not.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace vigor::marker_tracker {

struct BlobOptions {
  double threshold = 170;      // grey level: brighter pixels belong to a blob
  double min_area = 8;         // px, thresholded
  double max_area = 4000;      // px
  double max_elongation = 2.5; // ratio of the principal axes: a streak or an edge is no patch
};

struct Blob {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // px, pixel centres at integers
  double area = 0;        // thresholded pixels
  double peak = 0;        // brightest grey level
  double elongation = 1;  // principal axes ratio, >= 1
};

// Blobs whose centre lies inside `roi` (clipped to the image); CV_8UC1 only.
std::vector<Blob> detect_blobs(const cv::Mat& gray, const cv::Rect& roi,
                               const BlobOptions& options);

}  // namespace vigor::marker_tracker
