#pragma once
// Test images with exact anti-aliasing: each pixel is the area average of convex polygons drawn
// in painter's order (later over earlier), estimated with a dense sub-pixel grid near edges.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace vigor::edge_tracker::testing {

struct GreyPolygon {
  std::vector<Eigen::Vector2d> corners;  // convex, image coordinates (pixel centres at integers)
  double grey = 200;
};

cv::Mat render_polygons(int width, int height, const std::vector<GreyPolygon>& polygons,
                        double background, int subsamples = 32);

// The half-plane n . (x - point) > 0 at grey `inside`, the rest at `outside`.
cv::Mat render_half_plane(int width, int height, const Eigen::Vector2d& point,
                          const Eigen::Vector2d& normal, double inside, double outside,
                          int subsamples = 64);

}  // namespace vigor::edge_tracker::testing
