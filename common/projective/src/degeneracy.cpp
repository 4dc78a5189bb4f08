#include "vigor/projective/degeneracy.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

namespace vigor::projective {
namespace {

std::vector<cv::Point2d> to_cv(const std::vector<Eigen::Vector2d>& points) {
  std::vector<cv::Point2d> out;
  out.reserve(points.size());
  for (const auto& p : points) out.emplace_back(p.x(), p.y());
  return out;
}

}  // namespace

double line_residual_px(const std::vector<Eigen::Vector2d>& points) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(scatter / static_cast<double>(points.size()));
  return std::sqrt(std::max(eig.eigenvalues()(0), 0.0));
}

double plane_parallax_px(const std::vector<Eigen::Vector2d>& left,
                         const std::vector<Eigen::Vector2d>& right) {
  const cv::Mat H = cv::findHomography(to_cv(left), to_cv(right), 0);
  if (H.empty()) return 1e9;
  double sum = 0;
  for (std::size_t i = 0; i < left.size(); ++i) {
    const cv::Mat x = H * (cv::Mat_<double>(3, 1) << left[i].x(), left[i].y(), 1.0);
    const Eigen::Vector2d t(x.at<double>(0) / x.at<double>(2), x.at<double>(1) / x.at<double>(2));
    sum += (t - right[i]).squaredNorm();
  }
  return std::sqrt(sum / static_cast<double>(left.size()));
}

}  // namespace vigor::projective
