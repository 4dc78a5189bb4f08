#pragma once
// Camera calibration from chessboard views (Zhang's method as in OpenCV's calibrateCamera):
// corners by findChessboardCorners + cornerSubPix, then intrinsics, distortion and the RMS
// reprojection error, written as a ROS camera_info YAML.

#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>
#include <vigor/geometry/camera_model.hpp>

namespace vigor::calibration_tool {

struct ChessboardSpec {
  int inner_columns = 9;  // inner corners along a row
  int inner_rows = 6;     // inner corners along a column
  double square_size_m = 0.025;
};

struct CalibrationOptions {
  ChessboardSpec board;
  geometry::DistortionModel model = geometry::DistortionModel::kPlumbBob;
  int min_views = 5;  // fewer usable views is an error: the intrinsics would be guesses
};

struct ViewResult {
  std::string name;  // file name or caller's label
  bool found = false;
  std::string problem;  // why no board was found or the image was refused
  double rms_px = 0.0;  // this view's reprojection error after calibration
};

struct CalibrationResult {
  geometry::CameraIntrinsics intrinsics;
  double rms_px = 0.0;  // over every corner of every used view
  int used_views = 0;
  std::vector<ViewResult> views;
};

// Called once per image, after corner detection, in input order.
using Progress = std::function<void(const ViewResult& view, int index, int total)>;

// Corners of `board` in `image` (8-bit grey or BGR), refined to subpixel; empty if not found.
std::vector<cv::Point2f> find_chessboard(const cv::Mat& image, const ChessboardSpec& board);

// Throws std::runtime_error if images differ in size or fewer than min_views show the board.
CalibrationResult calibrate(const std::vector<cv::Mat>& images,
                            const std::vector<std::string>& names,
                            const CalibrationOptions& options, const Progress& progress = {});

// Every .png/.jpg/.jpeg/.bmp/.tif/.tiff/.pgm in `folder`, in name order.
CalibrationResult calibrate_folder(const std::string& folder, const CalibrationOptions& options,
                                   const Progress& progress = {});

// camera_info YAML plus `rms_reprojection_error_px` and `calibration_views` keys.
void save_calibration(const std::string& path, const CalibrationResult& result,
                      const std::string& camera_name);

}  // namespace vigor::calibration_tool
