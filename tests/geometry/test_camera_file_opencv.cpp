// OpenCV's own calibration files (cv::FileStorage YAML, XML, JSON) through load_camera_info_yaml:
// what OpenCV writes, what its docs show, and a refusal per field that names the file and field.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <limits>
#include <opencv2/core.hpp>
#include <string>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/test/files.hpp"

namespace vigor::geometry {
namespace {

std::string temp_name(const std::string& name) {
  return "vigor_test_geometry_cv_" + std::to_string(::getpid()) + "_" + name;
}

std::string error_of(const std::string& path) {
  return test::error_of([&] { load_camera_info_yaml(path); });
}

const cv::Matx33d kK(812.5, 0.0, 322.25, 0.0, 810.75, 241.5, 0.0, 0.0, 1.0);

// As OpenCV's calibration sample (samples/cpp/calibration.cpp, the camera_calibration tutorial)
// saves its result, extra keys included; `path`'s extension chooses YAML, XML or JSON.
std::string write_with_filestorage(const std::string& name, const cv::Mat& K, const cv::Mat& d,
                                   int fisheye_model = 0) {
  const std::string path = test::write_temp_file(temp_name(name), "");
  cv::FileStorage fs(path, cv::FileStorage::WRITE);
  fs << "calibration_time"
     << "Mon Jan  1 12:00:00 2024";
  fs << "nframes" << 25;
  fs << "image_width" << 640;
  fs << "image_height" << 480;
  fs << "board_width" << 9;
  fs << "board_height" << 6;
  fs << "square_size" << 0.025;
  fs << "flags" << 0;
  fs << "fisheye_model" << fisheye_model;
  fs << "camera_matrix" << K;
  fs << "distortion_coefficients" << d;
  fs << "avg_reprojection_error" << 0.21;
  fs << "per_view_reprojection_errors" << cv::Mat((cv::Mat_<float>(3, 1) << 0.2f, 0.25f, 0.18f));
  fs.release();
  return path;
}

cv::Mat plumb_bob() { return (cv::Mat_<double>(5, 1) << -0.21, 0.12, 0.001, -0.0005, 0.03); }

void expect_calibration(const CameraIntrinsics& k) {
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_EQ(k.K(), Eigen::Matrix3d(Eigen::Matrix3d::Map(kK.val).transpose()));
}

TEST(CameraFileOpenCv, ReadsWhatFileStorageWritesInEachFormat) {
  for (const std::string name : {"calib.yml", "calib.xml", "calib.json"}) {
    const CameraIntrinsics k =
        load_camera_info_yaml(write_with_filestorage(name, cv::Mat(kK), plumb_bob()));
    expect_calibration(k);
    EXPECT_EQ(k.distortion_model, DistortionModel::kPlumbBob) << name;
    EXPECT_EQ(k.distortion, (std::vector<double>{-0.21, 0.12, 0.001, -0.0005, 0.03})) << name;
  }
}

TEST(CameraFileOpenCv, FormatIsToldByContentNotExtension) {
  for (const std::string name : {"calib.yml", "calib.xml", "calib.json"}) {
    const std::string written = write_with_filestorage(name, cv::Mat(kK), plumb_bob());
    std::string text;
    {
      std::ifstream file(written);
      text.assign(std::istreambuf_iterator<char>(file), {});
    }
    const CameraIntrinsics k =
        load_camera_info_yaml(test::write_temp_file(temp_name(name + ".camera"), text));
    expect_calibration(k);
  }
}

TEST(CameraFileOpenCv, ReadsTheSampleOfOpenCvsDocs) {
  // The form of the camera_calibration tutorial's out_camera_data.yml, typed by hand.
  const std::string path = test::write_temp_file(temp_name("docs.yml"), R"(%YAML:1.0
---
calibration_time: "Mon 01 Jan 2024 12:00:00 CET"
image_width: 640
image_height: 480
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 6.5746697944293521e+02, 0., 3.1950000000000000e+02, 0.,
       6.5746697944293521e+02, 2.3950000000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ -4.1802327176423804e-01, 5.0715244063187526e-01, 0., 0.,
       -5.7843597214487474e-01 ]
avg_reprojection_error: 3.9259109564815407e-01
)");
  const CameraIntrinsics k = load_camera_info_yaml(path);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  EXPECT_DOUBLE_EQ(k.fx, 657.46697944293521);
  EXPECT_DOUBLE_EQ(k.fy, 657.46697944293521);
  EXPECT_DOUBLE_EQ(k.cx, 319.5);
  EXPECT_DOUBLE_EQ(k.cy, 239.5);
  EXPECT_EQ(k.skew, 0.0);
  EXPECT_EQ(k.distortion_model, DistortionModel::kPlumbBob);
  ASSERT_EQ(k.distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(k.distortion[4], -0.57843597214487474);
}

TEST(CameraFileOpenCv, ReadsInteractiveCalibrationKeys) {
  // opencv_interactive-calibration: cameraResolution (a cv::Size), cameraMatrix, dist_coeffs.
  const std::string path = test::write_temp_file(temp_name("interactive.xml"), "");
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "calibrationDate"
       << "Mon Jan  1 12:00:00 2024";
    fs << "framesCount" << 20;
    fs << "cameraResolution" << cv::Size(640, 480);
    fs << "cameraMatrix" << cv::Mat(kK);
    fs << "cameraMatrix_std_dev" << cv::Mat(cv::Mat::zeros(4, 1, CV_64F));
    fs << "dist_coeffs" << cv::Mat(plumb_bob().t());
    fs << "dist_coeffs_std_dev" << cv::Mat(cv::Mat::zeros(5, 1, CV_64F));
    fs << "avg_reprojection_error" << 0.3;
  }
  const CameraIntrinsics k = load_camera_info_yaml(path);
  expect_calibration(k);
  EXPECT_EQ(k.distortion_model, DistortionModel::kPlumbBob);
  EXPECT_EQ(k.distortion.size(), 5u);
}

TEST(CameraFileOpenCv, ModelFromFlagNameOrCount) {
  const cv::Mat rational =
      (cv::Mat_<double>(1, 8) << -0.2, 0.1, 0.001, 0.002, -0.01, 0.3, 0.2, 0.1);
  CameraIntrinsics k =
      load_camera_info_yaml(write_with_filestorage("rational.yml", cv::Mat(kK), rational));
  EXPECT_EQ(k.distortion_model, DistortionModel::kRationalPolynomial);
  EXPECT_EQ(k.distortion.size(), 8u);

  // cv::calibrateCamera with thin-prism / tilt flags off can still hand out 14 entries.
  cv::Mat fourteen = cv::Mat::zeros(1, 14, CV_64F);
  rational.copyTo(fourteen.colRange(0, 8));
  k = load_camera_info_yaml(write_with_filestorage("fourteen.yml", cv::Mat(kK), fourteen));
  EXPECT_EQ(k.distortion_model, DistortionModel::kRationalPolynomial);
  EXPECT_EQ(k.distortion.size(), 8u);

  const cv::Mat four = (cv::Mat_<double>(4, 1) << 0.1, -0.01, 0.001, -0.0001);
  k = load_camera_info_yaml(write_with_filestorage("fisheye.yml", cv::Mat(kK), four, 1));
  EXPECT_EQ(k.distortion_model, DistortionModel::kEquidistant);
  EXPECT_EQ(k.distortion, (std::vector<double>{0.1, -0.01, 0.001, -0.0001}));
}

TEST(CameraFileOpenCv, RefusalsNameFileAndField) {
  const auto refusal = [](const std::string& name, const cv::Mat& K, const cv::Mat& d,
                          int fisheye_model = 0) {
    return error_of(write_with_filestorage(name, K, d, fisheye_model));
  };
  const auto expect_has = [](const std::string& message, const std::string& part) {
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };

  expect_has(refusal("k34.yml", cv::Mat::eye(3, 4, CV_64F), plumb_bob()),
             "k34.yml: camera_matrix: expected a 3x3 matrix, got 3x4");

  cv::Mat K = cv::Mat(kK).clone();
  K.at<double>(0, 0) = std::numeric_limits<double>::quiet_NaN();
  expect_has(refusal("nan.yml", K, plumb_bob()),
             "nan.yml: camera_matrix: expected finite numbers, entry 0 is nan");

  K = cv::Mat(kK).clone();
  K.at<double>(1, 1) = -810.75;
  expect_has(refusal("fy.xml", K, plumb_bob()),
             "fy.xml: camera_matrix: expected positive fx (entry 0) and fy (entry 4)");

  K = cv::Mat(kK).clone();
  K.at<double>(0, 2) = 3222.5;  // a K at another resolution
  expect_has(refusal("cx.json", K, plumb_bob()),
             "cx.json: camera_matrix: principal point (3222.5, 241.5) is far outside the "
             "640x480 image");

  cv::Mat d = plumb_bob();
  d.at<double>(2) = std::numeric_limits<double>::infinity();
  expect_has(refusal("d_inf.yml", cv::Mat(kK), d),
             "d_inf.yml: distortion_coefficients: expected finite numbers, entry 2 is inf");

  expect_has(refusal("d4.yml", cv::Mat(kK), plumb_bob().rowRange(0, 4)),
             "d4.yml: distortion_coefficients: 4 coefficients are k1 k2 p1 p2");
  expect_has(refusal("d6.yml", cv::Mat(kK), cv::Mat::zeros(6, 1, CV_64F)),
             "d6.yml: distortion_coefficients: expected 4, 5, 8, 12 or 14 coefficients, got 6");
  cv::Mat prism = cv::Mat::zeros(1, 12, CV_64F);
  prism.at<double>(9) = 0.01;
  expect_has(refusal("prism.yml", cv::Mat(kK), prism),
             "prism.yml: distortion_coefficients: thin-prism and tilted-sensor coefficients");
  expect_has(refusal("fish5.yml", cv::Mat(kK), plumb_bob(), 1),
             "fish5.yml: distortion_coefficients: expected 4 coefficients for equidistant, got 5");
  expect_has(refusal("d22.yml", cv::Mat(kK), cv::Mat::zeros(2, 2, CV_64F)),
             "d22.yml: distortion_coefficients: expected a row or a column, got 2x2");
}

TEST(CameraFileOpenCv, RefusalsOfHandWrittenFiles) {
  const std::string K = R"(camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 800., 0., 320., 0., 800., 240., 0., 0., 1. ]
)";
  const std::string d = R"(distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
)";
  const std::string size = "image_width: 640\nimage_height: 480\n";
  const auto message = [](const std::string& name, const std::string& text) {
    return error_of(test::write_temp_file(temp_name(name), "%YAML:1.0\n---\n" + text));
  };
  const auto expect_has = [](const std::string& m, const std::string& part) {
    EXPECT_NE(m.find(part), std::string::npos) << m;
  };

  EXPECT_EQ(message("ok.yml", size + K + d), "");
  expect_has(message("no_k.yml", size + d),
             "no_k.yml: camera_matrix: missing key (or cameraMatrix, K)");
  expect_has(message("no_d.yml", size + K),
             "no_d.yml: distortion_coefficients: missing key (or distCoeffs, dist_coeffs, D)");
  expect_has(message("no_w.yml", "image_height: 480\n" + K + d),
             "no_w.yml: image_width: missing key (or cameraResolution)");
  expect_has(message("no_h.yml", "image_width: 640\n" + K + d),
             "no_h.yml: image_height: missing key");
  expect_has(message("w0.yml", "image_width: 0\nimage_height: 480\n" + K + d),
             "w0.yml: image_width: expected a positive integer, got 0");
  expect_has(message("short.yml", size + d +
                                      "camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
                                      "   dt: d\n   data: [ 800., 0., 320., 0., 800. ]\n"),
             "short.yml: camera_matrix: expected data of 9 numbers (3x3), got a list of 5");
  expect_has(message("plain.yml", size + d + "camera_matrix: [ 800, 0, 320 ]\n"),
             "plain.yml: camera_matrix: expected an opencv-matrix (rows, cols, dt, data), got a "
             "list of 3");
  expect_has(message("twice.yml", size + K + d +
                                      "K: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n"
                                      "   data: [ 800., 0., 320., 0., 800., 240., 0., 0., 1. ]\n"),
             "twice.yml: camera_matrix: and K both given; keep one");
  expect_has(message("model.yml", size + K + d + "distortion_model: brown\n"),
             "model.yml: distortion_model: expected one of plumb_bob, rational_polynomial, "
             "equidistant, none, got 'brown'");

  const std::string broken = message("broken.yml", size + "camera_matrix: [ 800, \n");
  expect_has(broken, "broken.yml:5: not a readable OpenCV FileStorage file: Missing , between");

  // Without its first line OpenCV would not read it; the opencv-matrix tags still tell.
  const std::string headless = test::write_temp_file(temp_name("headless.yml"), size + K + d);
  EXPECT_EQ(load_camera_info_yaml(headless).fx, 800.0);
  std::string misindented = size + K;
  misindented.replace(misindented.find("   data"), 3, "  ");
  expect_has(error_of(test::write_temp_file(temp_name("headless_bad.yml"), misindented)),
             "headless_bad.yml:7: not a readable OpenCV FileStorage file: Incorrect indentation");
}

}  // namespace
}  // namespace vigor::geometry
