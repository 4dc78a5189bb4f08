#include "vigor/track_tool/overlay.hpp"

#include <opencv2/imgproc.hpp>

namespace vigor::track_tool {
namespace {

const cv::Scalar kEdgeColour(0, 220, 255);  // BGR yellow
const cv::Scalar kInlierColour(0, 200, 0);
const cv::Scalar kOutlierColour(0, 0, 255);

cv::Point2f to_cv(const Eigen::Vector2d& p) {
  return {static_cast<float>(p.x()), static_cast<float>(p.y())};
}

}  // namespace

cv::Mat draw_overlay(const OverlayInput& input) {
  cv::Mat canvas;
  cv::cvtColor(input.gray, canvas, cv::COLOR_GRAY2BGR);
  // Each segment as a polyline: with lens distortion a straight edge projects to a curve.
  constexpr int kPieces = 16;
  for (const auto& segment : input.segments) {
    std::vector<cv::Point> points;
    for (int i = 0; i <= kPieces; ++i) {
      const Eigen::Vector3d p = segment.start + (segment.end - segment.start) * (double(i) / kPieces);
      Eigen::Vector2d pixel;
      if (input.camera.project(input.camera_from_object * p, pixel)) {
        points.emplace_back(cvRound(pixel.x() * 16), cvRound(pixel.y() * 16));
      } else if (points.size() > 1) {
        cv::polylines(canvas, points, false, kEdgeColour, 1, cv::LINE_AA, 4);
        points.clear();
      }
    }
    if (points.size() > 1) cv::polylines(canvas, points, false, kEdgeColour, 1, cv::LINE_AA, 4);
  }
  for (size_t i = 0; i < input.measurements.size(); ++i) {
    const bool inlier = i < input.weights.size() && input.weights[i] >= input.inlier_weight;
    cv::circle(canvas, to_cv(input.measurements[i].node.pixel), 2,
               inlier ? kInlierColour : kOutlierColour, cv::FILLED, cv::LINE_AA);
  }
  return canvas;
}

}  // namespace vigor::track_tool
