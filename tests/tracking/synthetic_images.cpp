#include "synthetic_images.hpp"

#include <algorithm>
#include <cmath>

namespace vigor::edge_tracker::testing {

namespace {

// Signed distance-like value of p to the convex polygon: > 0 inside (CCW or CW handled).
bool inside_convex(const std::vector<Eigen::Vector2d>& c, const Eigen::Vector2d& p) {
  int sign = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    const Eigen::Vector2d a = c[i], b = c[(i + 1) % c.size()];
    const double cross = (b - a).x() * (p - a).y() - (b - a).y() * (p - a).x();
    const int s = cross > 0 ? 1 : (cross < 0 ? -1 : 0);
    if (s == 0) continue;
    if (sign == 0) sign = s;
    if (s != sign) return false;
  }
  return true;
}

double distance_to_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

}  // namespace

cv::Mat render_polygons(int width, int height, const std::vector<GreyPolygon>& polygons,
                        double background, int subsamples) {
  cv::Mat image(height, width, CV_8UC1);
  auto grey_at = [&](const Eigen::Vector2d& p) {
    double g = background;
    for (const GreyPolygon& poly : polygons) {
      if (inside_convex(poly.corners, p)) g = poly.grey;
    }
    return g;
  };
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Eigen::Vector2d centre(x, y);
      bool near_edge = false;
      for (const GreyPolygon& poly : polygons) {
        for (size_t i = 0; i < poly.corners.size() && !near_edge; ++i) {
          near_edge = distance_to_segment(poly.corners[i], poly.corners[(i + 1) % poly.corners.size()],
                                          centre) < 0.75;
        }
      }
      double value = 0;
      if (!near_edge) {
        value = grey_at(centre);
      } else {
        for (int j = 0; j < subsamples; ++j) {
          for (int i = 0; i < subsamples; ++i) {
            value += grey_at(centre + Eigen::Vector2d((i + 0.5) / subsamples - 0.5,
                                                      (j + 0.5) / subsamples - 0.5));
          }
        }
        value /= subsamples * subsamples;
      }
      image.at<uchar>(y, x) = cv::saturate_cast<uchar>(value);
    }
  }
  return image;
}

cv::Mat render_half_plane(int width, int height, const Eigen::Vector2d& point,
                          const Eigen::Vector2d& normal, double inside, double outside,
                          int subsamples) {
  cv::Mat image(height, width, CV_8UC1);
  const Eigen::Vector2d n = normal.normalized();
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const Eigen::Vector2d centre(x, y);
      const double distance = n.dot(centre - point);
      double coverage = distance > 0 ? 1.0 : 0.0;
      if (std::abs(distance) < 0.75) {
        int count = 0;
        for (int j = 0; j < subsamples; ++j) {
          for (int i = 0; i < subsamples; ++i) {
            const Eigen::Vector2d p = centre + Eigen::Vector2d((i + 0.5) / subsamples - 0.5,
                                                               (j + 0.5) / subsamples - 0.5);
            count += n.dot(p - point) > 0;
          }
        }
        coverage = static_cast<double>(count) / (subsamples * subsamples);
      }
      // Rounded to 8 bits as a camera would.
      image.at<uchar>(y, x) = cv::saturate_cast<uchar>(outside + coverage * (inside - outside));
    }
  }
  return image;
}

}  // namespace vigor::edge_tracker::testing
