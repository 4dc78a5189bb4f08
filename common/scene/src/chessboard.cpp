#include <algorithm>
#include <stdexcept>

#include <vigor/scene/renderer.hpp>

#include "canvas.hpp"

namespace vigor::scene {

std::vector<Eigen::Vector3d> chessboard_inner_corners(const ChessboardSpec& spec) {
  std::vector<Eigen::Vector3d> corners;
  for (int j = 1; j < spec.rows; ++j)
    for (int i = 1; i < spec.cols; ++i) corners.emplace_back(i * spec.square, j * spec.square, 0.0);
  return corners;
}

cv::Mat render_chessboard(const ChessboardSpec& spec, const Eigen::Isometry3d& camera_from_board,
                          const geometry::CameraModel& camera, const RenderOptions& options) {
  if (spec.cols < 2 || spec.rows < 2 || !(spec.square > 0) || spec.margin < 0)
    throw std::invalid_argument("render_chessboard: need cols, rows >= 2, square > 0, margin >= 0");
  // Corner detectors are more sensitive to the supersampling's 1/ss quantisation than edge
  // trackers (3x3: 0.17 px mean corner error with cv::cornerSubPix, 8x8: 0.07 px); one-off images
  // can afford the finer canvas.
  constexpr int kChessboardSupersampling = 8;
  detail::ImagePipeline pipeline(camera, std::max(options.supersampling, kChessboardSupersampling));
  auto quad = [&](double x0, double y0, double x1, double y1) {
    return std::vector<Eigen::Vector3d>{camera_from_board * Eigen::Vector3d(x0, y0, 0), camera_from_board * Eigen::Vector3d(x1, y0, 0),
                                        camera_from_board * Eigen::Vector3d(x1, y1, 0), camera_from_board * Eigen::Vector3d(x0, y1, 0)};
  };
  const double s = spec.square, m = spec.margin;
  pipeline.fill_polygon(quad(-m, -m, spec.cols * s + m, spec.rows * s + m), spec.white);
  for (int j = 0; j < spec.rows; ++j)
    for (int i = 0; i < spec.cols; ++i)
      if ((i + j) % 2 == 0) pipeline.fill_polygon(quad(i * s, j * s, (i + 1) * s, (j + 1) * s), spec.black);
  cv::RNG rng(options.seed);
  return pipeline.compose(cv::Mat(), options.background.grey, {options.blur_sigma, options.noise_sigma}, rng);
}

}  // namespace vigor::scene
