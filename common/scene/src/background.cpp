#include "background.hpp"

#include "polygon.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace vigor::scene::detail {
namespace {

constexpr int kTextureSize = 2048;

cv::Mat make_texture(const BackgroundOptions& options) {
  cv::RNG rng(options.texture_seed);
  // Low-frequency shading (stains, uneven light) ...
  cv::Mat coarse(16, 16, CV_32F);
  rng.fill(coarse, cv::RNG::NORMAL, 0.0, 12.0);
  cv::Mat texture;
  cv::resize(coarse, texture, cv::Size(kTextureSize, kTextureSize), 0, 0, cv::INTER_CUBIC);
  texture += options.grey;
  // ... clutter: plates, marks, cables and bolts of random grey ...
  const double texel = 2.0 * options.table_half_size / kTextureSize;  // metres per texel
  auto grey = [&]() { return cv::Scalar(std::clamp(options.grey + rng.gaussian(45.0), 5.0, 250.0)); };
  for (int i = 0; i < 60; ++i) {
    const cv::Point2f center(rng.uniform(0.f, static_cast<float>(kTextureSize)), rng.uniform(0.f, static_cast<float>(kTextureSize)));
    const cv::Size2f size(static_cast<float>(rng.uniform(0.01, 0.12) / texel), static_cast<float>(rng.uniform(0.01, 0.12) / texel));
    cv::RotatedRect rect(center, size, rng.uniform(0.f, 180.f));
    cv::Point2f corners[4];
    rect.points(corners);
    std::vector<cv::Point> polygon(corners, corners + 4);
    cv::fillConvexPoly(texture, polygon, grey(), cv::LINE_AA);
  }
  for (int i = 0; i < 40; ++i) {
    const cv::Point a(rng.uniform(0, kTextureSize), rng.uniform(0, kTextureSize));
    const cv::Point b(rng.uniform(0, kTextureSize), rng.uniform(0, kTextureSize));
    cv::line(texture, a, b, grey(), std::max(1, static_cast<int>(rng.uniform(0.001, 0.006) / texel)), cv::LINE_AA);
  }
  for (int i = 0; i < 80; ++i) {
    const cv::Point c(rng.uniform(0, kTextureSize), rng.uniform(0, kTextureSize));
    cv::circle(texture, c, std::max(1, static_cast<int>(rng.uniform(0.002, 0.012) / texel)), grey(), cv::FILLED, cv::LINE_AA);
  }
  // ... and fine grain.
  cv::Mat grain(texture.size(), CV_32F);
  rng.fill(grain, cv::RNG::NORMAL, 0.0, 4.0);
  texture += grain;
  cv::Mat out;
  texture.convertTo(out, CV_8U);
  return out;
}

}  // namespace

TableBackground::TableBackground(const BackgroundOptions& options) : options_(options) {
  if (options_.textured) texture_ = make_texture(options_);
}

cv::Mat TableBackground::render(const Eigen::Isometry3d& camera_from_object, const PinholeView& pinhole) {
  if (!options_.textured) return {};
  const double h = options_.table_half_size, texel = 2.0 * h / kTextureSize;
  // Texel (i, j) -> object point (x, y, table_z) -> camera -> pinhole pixel.
  Eigen::Matrix3d texel_to_plane;
  texel_to_plane << texel, 0, -h + 0.5 * texel, 0, texel, -h + 0.5 * texel, 0, 0, 1;
  const Eigen::Matrix3d R = camera_from_object.linear();
  Eigen::Matrix3d plane_to_camera;
  plane_to_camera << R.col(0), R.col(1), R.col(2) * options_.table_z + camera_from_object.translation();
  const Eigen::Matrix3d H = pinhole.K() * plane_to_camera * texel_to_plane;
  cv::Mat h_cv(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) h_cv.at<double>(r, c) = H(r, c);
  const cv::Size size(pinhole.width, pinhole.height);
  cv::warpPerspective(texture_, result_, h_cv, size, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(options_.grey * 0.5));

  // The homography also maps rays that meet the plane behind the camera: keep only the table
  // quad's part in front of the camera.
  const Eigen::Vector3d corners[4] = {{-h, -h, options_.table_z}, {h, -h, options_.table_z}, {h, h, options_.table_z}, {-h, h, options_.table_z}};
  bool all_in_front = true;
  for (const auto& c : corners) all_in_front = all_in_front && (camera_from_object * c).z() > 1e-3;
  if (!all_in_front) {
    std::vector<Eigen::Vector2d> projected;
    constexpr double kNear = 1e-3;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = camera_from_object * corners[i], q = camera_from_object * corners[(i + 1) % 4];
      if (p.z() >= kNear) projected.push_back(pinhole.project(p));
      if ((p.z() >= kNear) != (q.z() >= kNear)) projected.push_back(pinhole.project(p + (kNear - p.z()) / (q.z() - p.z()) * (q - p)));
    }
    clip_to_rectangle(projected, -pinhole.width, -pinhole.height, 2.0 * pinhole.width, 2.0 * pinhole.height);
    std::vector<cv::Point> polygon;
    for (const auto& u : projected) polygon.emplace_back(static_cast<int>(std::lround(u.x() * 16)), static_cast<int>(std::lround(u.y() * 16)));
    mask_ = cv::Mat::zeros(size, CV_8U);
    if (polygon.size() >= 3) cv::fillPoly(mask_, std::vector<std::vector<cv::Point>>{polygon}, cv::Scalar(255), cv::LINE_8, 4);
    result_.setTo(cv::Scalar(options_.grey * 0.5), mask_ == 0);
  }
  return result_;
}

}  // namespace vigor::scene::detail
