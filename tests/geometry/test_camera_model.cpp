// The camera of eqs. 1-4 with distortion: against OpenCV and against finite differences.
#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <random>
#include <vector>

#include "vigor/geometry/camera_model.hpp"

namespace vigor::geometry {
namespace {

CameraIntrinsics intrinsics_for(DistortionModel model) {
  CameraIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = 812.5;
  k.fy = 798.25;
  k.cx = 322.1;
  k.cy = 236.7;
  k.distortion_model = model;
  switch (model) {
    case DistortionModel::kPlumbBob:
      k.distortion = {-0.28, 0.11, 0.0012, -0.0008, -0.02};
      break;
    case DistortionModel::kRationalPolynomial:
      k.distortion = {-0.25, 0.08, 0.0011, -0.0007, 0.01, 0.05, -0.02, 0.004};
      break;
    case DistortionModel::kEquidistant:
      k.distortion = {-0.05, 0.01, -0.004, 0.0007};
      break;
    case DistortionModel::kNone:
      break;
  }
  return k;
}

const DistortionModel kModels[] = {DistortionModel::kNone, DistortionModel::kPlumbBob,
                                   DistortionModel::kRationalPolynomial,
                                   DistortionModel::kEquidistant};

// Points in front of the camera, spread over (and a little beyond) the field of view.
std::vector<Eigen::Vector3d> points_in_view(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> xy(-0.45, 0.45), depth(0.2, 3.0);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < count; ++i) {
    const double z = depth(rng);
    out.emplace_back(xy(rng) * z, xy(rng) * z * 0.8, z);
  }
  return out;
}

TEST(CameraModel, WithoutDistortionIsEquations3And4) {
  CameraIntrinsics k;
  k.skew = 1.5;
  const CameraModel camera(k);
  const Eigen::Vector3d p(0.1, -0.05, 2.0);
  Eigen::Vector2d pixel;
  ASSERT_TRUE(camera.project(p, pixel));
  const Eigen::Vector3d uvw = k.K() * p;  // eq. 3 with E = [I 0]
  EXPECT_NEAR(pixel.x(), uvw.x() / uvw.z(), 1e-12);  // eq. 4
  EXPECT_NEAR(pixel.y(), uvw.y() / uvw.z(), 1e-12);
  EXPECT_FALSE(camera.project(Eigen::Vector3d(0, 0, 0), pixel));
  EXPECT_FALSE(camera.project(Eigen::Vector3d(0.1, 0.1, -1), pixel));
}

TEST(CameraModel, JacobianMatchesFiniteDifferencesForEveryModel) {
  for (const DistortionModel model : kModels) {
    const CameraModel camera(intrinsics_for(model));
    for (const Eigen::Vector3d& p : points_in_view(200, 7)) {
      Eigen::Vector2d pixel;
      Eigen::Matrix<double, 2, 3> J;
      ASSERT_TRUE(camera.project_with_jacobian(p, pixel, J));
      Eigen::Vector2d plain;
      ASSERT_TRUE(camera.project(p, plain));
      EXPECT_LT((pixel - plain).norm(), 1e-12);
      const double h = 1e-6;
      for (int c = 0; c < 3; ++c) {
        Eigen::Vector3d dp = Eigen::Vector3d::Zero();
        dp(c) = h;
        Eigen::Vector2d plus, minus;
        ASSERT_TRUE(camera.project(p + dp, plus));
        ASSERT_TRUE(camera.project(p - dp, minus));
        const Eigen::Vector2d numeric = (plus - minus) / (2 * h);
        EXPECT_LT((numeric - J.col(c)).norm(), 1e-4 * (1 + J.col(c).norm()))
            << to_string(model) << " column " << c << " at " << p.transpose();
      }
    }
  }
}

TEST(CameraModel, MatchesOpenCvProjectPoints) {
  for (const DistortionModel model : kModels) {
    const CameraIntrinsics k = intrinsics_for(model);
    const CameraModel camera(k);
    const auto points = points_in_view(300, 11);
    std::vector<cv::Point3d> object;
    for (const auto& p : points) object.emplace_back(p.x(), p.y(), p.z());
    cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
    cv::Mat dist(k.distortion, true);
    std::vector<cv::Point2d> image;
    const cv::Vec3d zero(0, 0, 0);
    if (model == DistortionModel::kEquidistant) {
      cv::fisheye::projectPoints(object, image, zero, zero, K, dist);
    } else {
      if (dist.empty()) dist = cv::Mat::zeros(5, 1, CV_64F);
      cv::projectPoints(object, zero, zero, K, dist, image);
    }
    ASSERT_EQ(image.size(), points.size());
    for (size_t i = 0; i < points.size(); ++i) {
      Eigen::Vector2d pixel;
      ASSERT_TRUE(camera.project(points[i], pixel));
      EXPECT_NEAR(pixel.x(), image[i].x, 1e-6) << to_string(model) << " point " << i;
      EXPECT_NEAR(pixel.y(), image[i].y, 1e-6) << to_string(model) << " point " << i;
    }
  }
}

TEST(CameraModel, FisheyeSkewMatchesOpenCvAlpha) {
  CameraIntrinsics k = intrinsics_for(DistortionModel::kEquidistant);
  const double alpha = 0.002;
  k.skew = alpha * k.fx;
  const CameraModel camera(k);
  const auto points = points_in_view(50, 13);
  std::vector<cv::Point3d> object;
  for (const auto& p : points) object.emplace_back(p.x(), p.y(), p.z());
  cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  std::vector<cv::Point2d> image;
  const cv::Vec3d zero(0, 0, 0);
  cv::fisheye::projectPoints(object, image, zero, zero, K, cv::Mat(k.distortion, true), alpha);
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector2d pixel;
    ASSERT_TRUE(camera.project(points[i], pixel));
    EXPECT_NEAR(pixel.x(), image[i].x, 1e-6);
    EXPECT_NEAR(pixel.y(), image[i].y, 1e-6);
  }
}

TEST(CameraModel, UnprojectInvertsProject) {
  for (const DistortionModel model : kModels) {
    const CameraModel camera(intrinsics_for(model));
    for (const Eigen::Vector3d& p : points_in_view(200, 17)) {
      Eigen::Vector2d pixel;
      ASSERT_TRUE(camera.project(p, pixel));
      const Eigen::Vector3d ray = camera.unproject(pixel);
      EXPECT_EQ(ray.z(), 1.0);
      EXPECT_LT((ray - p / p.z()).norm(), 1e-9) << to_string(model) << " " << p.transpose();
    }
  }
}

TEST(CameraModel, InImageAndValidation) {
  const CameraModel camera(CameraIntrinsics{});
  EXPECT_TRUE(camera.in_image({0, 0}));
  EXPECT_TRUE(camera.in_image({639, 479}));
  EXPECT_FALSE(camera.in_image({639.5, 10}));
  EXPECT_FALSE(camera.in_image({-0.1, 10}));
  EXPECT_FALSE(camera.in_image({5, 5}, 10));
  EXPECT_TRUE(camera.in_image({10, 10}, 10));

  CameraIntrinsics bad;
  bad.fx = 0;
  EXPECT_THROW(CameraModel{bad}, std::invalid_argument);
  bad = CameraIntrinsics{};
  bad.width = 0;
  EXPECT_THROW(CameraModel{bad}, std::invalid_argument);
  bad = CameraIntrinsics{};
  bad.distortion_model = DistortionModel::kEquidistant;
  bad.distortion = {0, 0, 0, 0, 0};
  EXPECT_THROW(CameraModel{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace vigor::geometry
