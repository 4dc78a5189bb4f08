// ROS camera_info YAML: round trip, the monocular defaults, and errors that name the key and the
// line.
#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <string>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/test/files.hpp"

namespace vigor::geometry {
namespace {

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("vigor_test_geometry_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

std::string write(const std::string& name, const std::string& text) {
  return test::write_temp_file("vigor_test_geometry_" + std::to_string(::getpid()) + "_" + name,
                               text);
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
  return test::error_of([&] { load_camera_info_yaml(path); });
}

// `text` without the top-level entry `key` and its indented lines.
std::string without(std::string text, const std::string& key) {
  const auto start = text.find(key + ":");
  auto end = text.find('\n', start) + 1;
  while (end < text.size() && text[end] == ' ') end = text.find('\n', end) + 1;
  return text.erase(start, end - start);
}

// What the default logger says at debug level while `f` runs.
std::string debug_log_of(const std::function<void()>& f) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(16);
  const auto previous = spdlog::default_logger();
  auto logger = std::make_shared<spdlog::logger>("test", sink);
  logger->set_level(spdlog::level::debug);
  spdlog::set_default_logger(logger);
  f();
  spdlog::set_default_logger(previous);
  std::string text;
  for (const std::string& line : sink->last_formatted()) text += line;
  return text;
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

TEST(CameraInfoYaml, MonocularFileNeedsNoRectificationNorProjection) {
  const std::string mono = without(without(kRosFile, "rectification_matrix"), "projection_matrix");
  ASSERT_EQ(mono.find("rectification_matrix"), std::string::npos) << mono;
  ASSERT_EQ(mono.find("projection_matrix"), std::string::npos) << mono;
  CameraIntrinsics k;
  const std::string log =
      debug_log_of([&] { k = load_camera_info_yaml(write("mono.yaml", mono)); });
  const CameraIntrinsics full = load_camera_info_yaml(write("full.yaml", kRosFile));
  EXPECT_EQ(k.width, full.width);
  EXPECT_EQ(k.height, full.height);
  EXPECT_EQ(k.K(), full.K());
  EXPECT_EQ(k.distortion_model, full.distortion_model);
  EXPECT_EQ(k.distortion, full.distortion);
  EXPECT_NE(log.find("mono.yaml: monocular defaults taken: rectification_matrix = I, "
                     "projection_matrix = [K | 0]"),
            std::string::npos)
      << log;

  const std::string no_projection = without(kRosFile, "projection_matrix");
  const std::string one =
      debug_log_of([&] { load_camera_info_yaml(write("no_p.yaml", no_projection)); });
  EXPECT_NE(one.find("defaults taken: projection_matrix = [K | 0]"), std::string::npos) << one;
  EXPECT_EQ(one.find("rectification_matrix"), std::string::npos) << one;
  EXPECT_EQ(
      debug_log_of([&] { load_camera_info_yaml(write("full.yaml", kRosFile)); }).find("defaults"),
      std::string::npos);
}

TEST(CameraInfoYaml, PresentRectificationAndProjectionAreStillChecked) {
  const auto with = [](const std::string& from, const std::string& to) {
    std::string text = kRosFile;
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  std::string message = error_of(write("rect_rows.yaml", with("rectification_matrix:\n  rows: 3",
                                                              "rectification_matrix:\n  rows: 2")));
  EXPECT_NE(message.find("rect_rows.yaml:14: rectification_matrix.rows: expected 3, got 2"),
            std::string::npos)
      << message;

  message = error_of(
      write("proj_cols.yaml", with("rows: 3\n  cols: 4\n  data: [1210.5, 0, 641.2, 0, 0, 1208.75, "
                                   "509.9, 0, 0, 0, 1, 0]",
                                   "rows: 3\n  cols: 3\n  data: [1210.5, 0, 641.2, 0, 1208.75, "
                                   "509.9, 0, 0, 1]")));
  EXPECT_NE(message.find("proj_cols.yaml:19: projection_matrix.cols: expected 4, got 3"),
            std::string::npos)
      << message;

  message = error_of(
      write("proj_nan.yaml", with("[1210.5, 0, 641.2, 0, 0,", "[1210.5, 0, 641.2, .nan, 0,")));
  EXPECT_NE(message.find("proj_nan.yaml:20: projection_matrix.data[3]: expected a finite number"),
            std::string::npos)
      << message;

  message = error_of(
      write("proj_empty.yaml", without(kRosFile, "projection_matrix") + "projection_matrix:\n"));
  EXPECT_NE(message.find("projection_matrix: expected a map with rows, cols, data, got nothing"),
            std::string::npos)
      << message;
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

  text = kRosFile;
  text.replace(text.find("641.2, 0, 1208.75"), 5, "1941.2");  // cx beyond 1.5 x 1280
  message = error_of(write("far_cx.yaml", text));
  EXPECT_NE(message.find("far_cx.yaml:7: camera_matrix.data: principal point (1941.2, 509.9) is "
                         "far outside the 1280x1024 image"),
            std::string::npos)
      << message;

  EXPECT_NE(error_of(temp_path("does_not_exist.yaml")).find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace vigor::geometry
