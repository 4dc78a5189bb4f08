#include "image_sampling.hpp"

#include <algorithm>
#include <cmath>

namespace vigor::edge_tracker::detail {

double bilinear(const cv::Mat& gray, double x, double y) {
  const int max_x = gray.cols - 1, max_y = gray.rows - 1;
  x = std::clamp(x, 0.0, static_cast<double>(max_x));
  y = std::clamp(y, 0.0, static_cast<double>(max_y));
  const int x0 = std::min(static_cast<int>(x), std::max(max_x - 1, 0));
  const int y0 = std::min(static_cast<int>(y), std::max(max_y - 1, 0));
  const int x1 = std::min(x0 + 1, max_x), y1 = std::min(y0 + 1, max_y);
  const double fx = x - x0, fy = y - y0;
  const uchar* row0 = gray.ptr<uchar>(y0);
  const uchar* row1 = gray.ptr<uchar>(y1);
  const double top = row0[x0] + fx * (row0[x1] - row0[x0]);
  const double bottom = row1[x0] + fx * (row1[x1] - row1[x0]);
  return top + fy * (bottom - top);
}

Eigen::Vector2d gradient(const cv::Mat& gray, const Eigen::Vector2d& p) {
  return 0.5 * Eigen::Vector2d(bilinear(gray, p.x() + 1, p.y()) - bilinear(gray, p.x() - 1, p.y()),
                               bilinear(gray, p.x(), p.y() + 1) - bilinear(gray, p.x(), p.y() - 1));
}

}  // namespace vigor::edge_tracker::detail
