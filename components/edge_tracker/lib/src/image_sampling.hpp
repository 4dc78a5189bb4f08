#pragma once
// Bilinear reads of an 8-bit grey image (private to the library).

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace vigor::edge_tracker::detail {

// Grey level at a sub-pixel position (pixel centres at integers), the border replicated.
double bilinear(const cv::Mat& gray, double x, double y);

// Image gradient (d/dx, d/dy) at a sub-pixel position, central differences over one pixel.
Eigen::Vector2d gradient(const cv::Mat& gray, const Eigen::Vector2d& p);

}  // namespace vigor::edge_tracker::detail
