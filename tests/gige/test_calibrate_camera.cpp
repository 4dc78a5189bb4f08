// Chessboard calibration on synthetic views: a chessboard texture warped through a known K and
// poses (plus known lens distortion), so the recovered intrinsics can be checked against truth.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vigor/calibration_tool/chessboard_calibration.hpp>
#include <vigor/geometry/camera_model.hpp>

namespace {

using vigor::calibration_tool::CalibrationOptions;
using vigor::calibration_tool::ChessboardSpec;

constexpr int kWidth = 640, kHeight = 480;
constexpr int kSupersample = 2;  // render at 2x and average down: anti-aliased edges
constexpr int kTexturePxPerSquare = 64;

struct TrueCamera {
  double fx = 812.0, fy = 806.0, cx = 327.0, cy = 236.0;
  std::vector<double> distortion = {-0.12, 0.05, 0.0008, -0.0005, 0.0};
  cv::Matx33d K() const { return {fx, 0, cx, 0, fy, cy, 0, 0, 1}; }
};

// White margin of one square around (columns+1) x (rows+1) squares.
cv::Mat chessboard_texture(const ChessboardSpec& b) {
  const int squares_x = b.inner_columns + 1, squares_y = b.inner_rows + 1;
  cv::Mat t((squares_y + 2) * kTexturePxPerSquare, (squares_x + 2) * kTexturePxPerSquare, CV_8U,
            cv::Scalar(255));
  for (int y = 0; y < squares_y; ++y) {
    for (int x = 0; x < squares_x; ++x) {
      if ((x + y) % 2 == 0) {
        t(cv::Rect((x + 1) * kTexturePxPerSquare, (y + 1) * kTexturePxPerSquare,
                   kTexturePxPerSquare, kTexturePxPerSquare))
            .setTo(0);
      }
    }
  }
  return t;
}

// The view of the board (its first inner corner at the board origin) from `camera_from_board`.
cv::Mat render_view(const cv::Mat& texture, const ChessboardSpec& b, const TrueCamera& cam,
                    const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
  cv::Matx33d R;
  cv::Rodrigues(rvec, R);
  // Texture pixel -> board metres: the first inner corner is 2 squares from the texture corner.
  const double s = b.square_size_m / kTexturePxPerSquare;
  const double o = -2.0 * b.square_size_m;
  const cv::Matx33d board_from_texture(s, 0, o, 0, s, o, 0, 0, 1);
  const cv::Matx33d plane(R(0, 0), R(0, 1), tvec[0], R(1, 0), R(1, 1), tvec[1], R(2, 0), R(2, 1),
                          tvec[2]);
  const cv::Matx33d up(kSupersample, 0, (kSupersample - 1) / 2.0, 0, kSupersample,
                       (kSupersample - 1) / 2.0, 0, 0, 1);
  const cv::Matx33d H = up * cam.K() * plane * board_from_texture;
  cv::Mat big, undistorted;
  cv::warpPerspective(texture, big, H, cv::Size(kWidth * kSupersample, kHeight * kSupersample),
                      cv::INTER_AREA, cv::BORDER_CONSTANT, cv::Scalar(128));
  cv::resize(big, undistorted, cv::Size(kWidth, kHeight), 0, 0, cv::INTER_AREA);

  // Distort: output pixel (distorted) -> undistorted pixel where the pinhole image is sampled.
  std::vector<cv::Point2f> distorted_pixels;
  distorted_pixels.reserve(kWidth * kHeight);
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) distorted_pixels.emplace_back(u, v);
  }
  std::vector<cv::Point2f> ideal;
  cv::undistortPoints(distorted_pixels, ideal, cam.K(), cam.distortion, cv::noArray(), cam.K(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-9));
  cv::Mat map_x(kHeight, kWidth, CV_32F), map_y(kHeight, kWidth, CV_32F);
  for (int i = 0; i < kWidth * kHeight; ++i) {
    map_x.at<float>(i / kWidth, i % kWidth) = ideal[i].x;
    map_y.at<float>(i / kWidth, i % kWidth) = ideal[i].y;
  }
  cv::Mat out;
  cv::remap(undistorted, out, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(128));
  return out;
}

struct Views {
  std::vector<cv::Mat> images;
  std::vector<std::string> names;
};

Views render_views(const ChessboardSpec& board, const TrueCamera& cam) {
  const cv::Mat texture = chessboard_texture(board);
  const double cx = board.inner_columns * board.square_size_m / 2;
  const double cy = board.inner_rows * board.square_size_m / 2;
  Views views;
  int i = 0;
  // Tilts about both axes and offsets across the image: what a careful operator would take.
  for (double ax : {-0.45, 0.0, 0.45}) {
    for (double ay : {-0.4, 0.0, 0.4}) {
      for (double distance : {0.6, 0.75}) {
        const cv::Vec3d rvec(ax, ay, 0.1 * (i % 3 - 1));
        cv::Matx33d R;
        cv::Rodrigues(rvec, R);
        // Board centre on the optical axis, shifted a little per view.
        const cv::Vec3d centre(0.04 * ((i % 5) - 2), 0.03 * ((i % 3) - 1), distance);
        const cv::Vec3d tvec = centre - R * cv::Vec3d(cx, cy, 0);
        views.images.push_back(render_view(texture, board, cam, rvec, tvec));
        views.names.push_back("view" + std::to_string(i++));
      }
    }
  }
  return views;
}

double relative_error(double estimate, double truth) { return std::abs(estimate - truth) / truth; }

TEST(CalibrateCamera, RecoversAKnownCameraFromSyntheticViews) {
  const ChessboardSpec board{9, 6, 0.03};
  const TrueCamera truth;
  const Views views = render_views(board, truth);

  CalibrationOptions options;
  options.board = board;
  int progress_lines = 0;
  const auto result =
      vigor::calibration_tool::calibrate(views.images, views.names, options,
                                  [&](const vigor::calibration_tool::ViewResult&, int index, int total) {
                                    EXPECT_EQ(index, progress_lines);
                                    EXPECT_EQ(total, static_cast<int>(views.images.size()));
                                    ++progress_lines;
                                  });
  EXPECT_EQ(progress_lines, static_cast<int>(views.images.size()));
  EXPECT_GE(result.used_views, 15);

  const auto& k = result.intrinsics;
  EXPECT_LT(relative_error(k.fx, truth.fx), 0.005) << "fx " << k.fx;
  EXPECT_LT(relative_error(k.fy, truth.fy), 0.005) << "fy " << k.fy;
  EXPECT_NEAR(k.cx, truth.cx, 3.0);
  EXPECT_NEAR(k.cy, truth.cy, 3.0);
  ASSERT_EQ(k.distortion.size(), 5u);
  EXPECT_NEAR(k.distortion[0], truth.distortion[0], 0.02) << "k1";
  EXPECT_LT(result.rms_px, 0.3);
  std::printf(
      "fx %.3f (true %.1f, %.3f %%), fy %.3f (true %.1f, %.3f %%), cx %.2f cy %.2f, k1 "
      "%.4f k2 %.4f, RMS %.4f px over %d views\n",
      k.fx, truth.fx, 100 * relative_error(k.fx, truth.fx), k.fy, truth.fy,
      100 * relative_error(k.fy, truth.fy), k.cx, k.cy, k.distortion[0], k.distortion[1],
      result.rms_px, result.used_views);
}

TEST(CalibrateCamera, FolderToCameraInfoYaml) {
  const ChessboardSpec board{9, 6, 0.03};
  const TrueCamera truth;
  const Views views = render_views(board, truth);
  const std::filesystem::path folder =
      std::filesystem::path(testing::TempDir()) / ("vigor_calib_views_" + std::to_string(getpid()));
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  for (std::size_t i = 0; i < views.images.size(); ++i) {
    cv::imwrite((folder / (views.names[i] + ".png")).string(), views.images[i]);
  }
  cv::imwrite((folder / "zz_blank.png").string(), cv::Mat(kHeight, kWidth, CV_8U, cv::Scalar(90)));

  CalibrationOptions options;
  options.board = board;
  std::vector<vigor::calibration_tool::ViewResult> seen;
  const auto result = vigor::calibration_tool::calibrate_folder(
      folder.string(), options,
      [&](const vigor::calibration_tool::ViewResult& view, int, int) { seen.push_back(view); });
  ASSERT_EQ(seen.size(), views.images.size() + 1);
  EXPECT_FALSE(seen.back().found);
  EXPECT_NE(seen.back().problem.find("no 9x6 chessboard"), std::string::npos);

  const std::string yaml = (folder / "camera_info.yaml").string();
  vigor::calibration_tool::save_calibration(yaml, result, "test_camera");
  const auto loaded = vigor::geometry::load_camera_info_yaml(yaml);
  EXPECT_EQ(loaded.width, kWidth);
  EXPECT_EQ(loaded.height, kHeight);
  EXPECT_NEAR(loaded.fx, result.intrinsics.fx, 1e-6);
  EXPECT_LT(relative_error(loaded.fx, truth.fx), 0.005);
  EXPECT_EQ(loaded.distortion_model, vigor::geometry::DistortionModel::kPlumbBob);
  std::ifstream in(yaml);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("rms_reprojection_error_px:"), std::string::npos) << text;
  std::filesystem::remove_all(folder);
}

TEST(CalibrateCamera, TooFewViewsIsAnError) {
  const ChessboardSpec board{9, 6, 0.03};
  Views views = render_views(board, TrueCamera{});
  views.images.resize(3);
  CalibrationOptions options;
  options.board = board;
  try {
    vigor::calibration_tool::calibrate(views.images, views.names, options);
    FAIL() << "calibrated from 3 views";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("found in 3 of 3 images, at least 5"), std::string::npos)
        << e.what();
  }
}

}  // namespace
