#pragma once
// The image pipeline behind the renderers: polygons filled on a supersampled canvas in the
// undistorted (pinhole) image, area-averaged to anti-alias their edges, composited over a
// background, remapped through the lens distortion, blurred and noised into a Mono8 image.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include <vigor/geometry/camera_model.hpp>

namespace vigor::scene::detail {

// The undistorted image the canvas covers: large enough that every pixel of the distorted camera
// image maps into it. Same focal lengths and skew as the camera, shifted principal point.
struct PinholeView {
  int width = 0, height = 0;
  double fx = 0, fy = 0, skew = 0, cx = 0, cy = 0;
  Eigen::Vector2d project(const Eigen::Vector3d& p_camera) const {
    const double x = p_camera.x() / p_camera.z(), y = p_camera.y() / p_camera.z();
    return {fx * x + skew * y + cx, fy * y + cy};
  }
  Eigen::Matrix3d K() const {
    Eigen::Matrix3d k;
    k << fx, skew, cx, 0, fy, cy, 0, 0, 1;
    return k;
  }
};

struct PostProcessing {
  double blur_sigma = 0;
  double noise_sigma = 0;
};

class ImagePipeline {
 public:
  ImagePipeline(const geometry::CameraModel& camera, int supersampling);

  const PinholeView& pinhole() const { return pinhole_; }
  const geometry::CameraModel& camera() const { return camera_; }

  // A convex polygon in camera coordinates, clipped at z = near, filled with a grey level.
  void fill_polygon(const std::vector<Eigen::Vector3d>& points_camera, double grey, double near = 1e-3);
  // A convex polygon in pinhole-image pixels.
  void fill_image_polygon(const std::vector<Eigen::Vector2d>& pinhole_pixels, double grey);
  // A disk facing the camera.
  void fill_disk(const Eigen::Vector3d& center_camera, double radius, double grey);
  // Bounds of what was drawn since the last compose, pinhole pixels (empty if nothing).
  cv::Rect drawn_bounds() const;

  // Finishes the frame: what was drawn over `background` (CV_8U, pinhole size; empty = uniform
  // `background_grey`), distorted, blurred, noised with `rng`; returns CV_8UC1 of the camera's size.
  cv::Mat compose(const cv::Mat& background, double background_grey, const PostProcessing& post, cv::RNG& rng);

 private:
  void fill_canvas_polygon(std::vector<cv::Point2d>& canvas_points, double grey);
  void mark_dirty(const cv::Rect& canvas_rect);

  geometry::CameraModel camera_;
  int ss_;
  PinholeView pinhole_;
  bool distorted_;
  cv::Mat map1_, map2_;        // remap tables, distorted pixel -> pinhole pixel
  cv::Mat canvas_;             // CV_8UC2: premultiplied grey, coverage (255 where drawn)
  cv::Rect dirty_;             // canvas pixels touched since the last compose
  cv::Mat small_, work_, distorted_image_, uniform_;
};

}  // namespace vigor::scene::detail
