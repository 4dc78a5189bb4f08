// ROS camera_info YAML: round trip, and errors that name the key and the line.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "vigor/geometry/camera_model.hpp"

namespace vigor::geometry {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("vigor_test_geometry_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

// A file as written by ROS camera_calibration.
const char* kRosFile = R"(image_width: 1280
image_height: 1024
camera_name: hand_camera
camera_matrix:
  rows: 3
  cols: 3
  data: [1210.5, 0.25, 641.2, 0, 1208.75, 509.9, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.21, 0.12, 0.001, -0.0005, 0.0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [1210.5, 0, 641.2, 0, 0, 1208.75, 509.9, 0, 0, 0, 1, 0]
)";

std::string error_of(const std::string& path) {
  try {
    load_camera_info_yaml(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(CameraInfoYaml, LoadsRosFile) {
  const CameraIntrinsics k = load_camera_info_yaml(write("ros.yaml", kRosFile));
  EXPECT_EQ(k.width, 1280);
  EXPECT_EQ(k.height, 1024);
  EXPECT_DOUBLE_EQ(k.fx, 1210.5);
  EXPECT_DOUBLE_EQ(k.skew, 0.25);
  EXPECT_DOUBLE_EQ(k.cx, 641.2);
  EXPECT_DOUBLE_EQ(k.fy, 1208.75);
  EXPECT_DOUBLE_EQ(k.cy, 509.9);
  EXPECT_EQ(k.distortion_model, DistortionModel::kPlumbBob);
  ASSERT_EQ(k.distortion.size(), 5u);
  EXPECT_DOUBLE_EQ(k.distortion[0], -0.21);
  EXPECT_DOUBLE_EQ(k.distortion[3], -0.0005);
}

TEST(CameraInfoYaml, SaveLoadRoundTripForEveryModel) {
  for (const auto& [model, coefficients] :
       std::vector<std::pair<DistortionModel, std::vector<double>>>{
           {DistortionModel::kNone, {}},
           {DistortionModel::kPlumbBob, {-0.2, 0.1, 0.001, 0.002, -0.01}},
           {DistortionModel::kRationalPolynomial, {-0.2, 0.1, 0.001, 0.002, -0.01, 0.3, 0.2, 0.1}},
           {DistortionModel::kEquidistant, {0.1, -0.01, 0.001, -0.0001}}}) {
    CameraIntrinsics k;
    k.width = 752;
    k.height = 480;
    k.fx = 701.123456789012;
    k.fy = 699.987654321098;
    k.skew = 0.125;
    k.cx = 377.3;
    k.cy = 241.9;
    k.distortion_model = model;
    k.distortion = coefficients;
    const std::string path = temp_path("round_trip.yaml");
    save_camera_info_yaml(path, k, "cam0");
    const CameraIntrinsics back = load_camera_info_yaml(path);
    EXPECT_EQ(back.width, k.width);
    EXPECT_EQ(back.height, k.height);
    EXPECT_EQ(back.fx, k.fx);
    EXPECT_EQ(back.fy, k.fy);
    EXPECT_EQ(back.skew, k.skew);
    EXPECT_EQ(back.cx, k.cx);
    EXPECT_EQ(back.cy, k.cy);
    EXPECT_EQ(back.distortion_model, k.distortion_model) << to_string(model);
    EXPECT_EQ(back.distortion, k.distortion) << to_string(model);
  }
}

TEST(CameraInfoYaml, MissingKeyNamesKeyAndLine) {
  std::string text = kRosFile;
  const auto start = text.find("distortion_model:");
  text.erase(start, text.find('\n', start) - start + 1);
  const std::string message = error_of(write("missing.yaml", text));
  EXPECT_NE(message.find("missing.yaml:1"), std::string::npos) << message;  // the top-level map
  EXPECT_NE(message.find("distortion_model"), std::string::npos) << message;
  EXPECT_NE(message.find("missing key"), std::string::npos) << message;

  std::string nested = kRosFile;
  const auto rows = nested.find("  rows: 3\n  cols: 3\n  data: [1210.5");
  nested.erase(rows, std::string("  rows: 3\n").size());
  const std::string nested_message = error_of(write("missing_rows.yaml", nested));
  EXPECT_NE(nested_message.find(":5: camera_matrix.rows: missing key"), std::string::npos)
      << nested_message;
}

TEST(CameraInfoYaml, WrongSizeNamesKeyAndLine) {
  std::string text = kRosFile;
  const std::string from = "data: [-0.21, 0.12, 0.001, -0.0005, 0.0]";
  text.replace(text.find(from), from.size(), "data: [-0.21, 0.12, 0.001, -0.0005]");
  std::string message = error_of(write("short.yaml", text));
  EXPECT_NE(message.find("short.yaml:12: distortion_coefficients.data"), std::string::npos)
      << message;

  text = kRosFile;
  const std::string k_from = "data: [1210.5, 0.25, 641.2, 0, 1208.75, 509.9, 0, 0, 1]";
  text.replace(text.find(k_from), k_from.size(), "data: [1210.5, 0.25, 641.2, 0, 1208.75, 509.9]");
  message = error_of(write("short_k.yaml", text));
  EXPECT_NE(message.find("short_k.yaml:7: camera_matrix.data: expected a list of 9 numbers"),
            std::string::npos)
      << message;

  text = kRosFile;
  text.replace(text.find("image_width: 1280"), 17, "image_width: wide");
  message = error_of(write("width.yaml", text));
  EXPECT_NE(message.find("width.yaml:1: image_width: expected a positive integer, got 'wide'"),
            std::string::npos)
      << message;

  text = kRosFile;
  text.replace(text.find("plumb_bob"), 9, "brown");
  message = error_of(write("model.yaml", text));
  EXPECT_NE(message.find("model.yaml:8: distortion_model"), std::string::npos) << message;

  EXPECT_NE(error_of(temp_path("does_not_exist.yaml")).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace vigor::geometry
