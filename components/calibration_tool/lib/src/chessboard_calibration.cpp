#include "vigor/calibration_tool/chessboard_calibration.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace vigor::calibration_tool {

namespace {

std::vector<cv::Point3f> board_points(const ChessboardSpec& board) {
  std::vector<cv::Point3f> points;
  for (int r = 0; r < board.inner_rows; ++r) {
    for (int c = 0; c < board.inner_columns; ++c) {
      points.emplace_back(static_cast<float>(c * board.square_size_m),
                          static_cast<float>(r * board.square_size_m), 0.0f);
    }
  }
  return points;
}

int opencv_flags(geometry::DistortionModel model) {
  switch (model) {
    case geometry::DistortionModel::kNone:
      return cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K1 | cv::CALIB_FIX_K2 | cv::CALIB_FIX_K3;
    case geometry::DistortionModel::kPlumbBob:
      return 0;
    case geometry::DistortionModel::kRationalPolynomial:
      return cv::CALIB_RATIONAL_MODEL;
    case geometry::DistortionModel::kEquidistant:
      break;
  }
  throw std::runtime_error("calibrate-camera: the equidistant (fisheye) model is not supported");
}

bool is_image_file(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  for (const char* e : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm"}) {
    if (ext == e) return true;
  }
  return false;
}

}  // namespace

std::vector<cv::Point2f> find_chessboard(const cv::Mat& image, const ChessboardSpec& board) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  const cv::Size pattern(board.inner_columns, board.inner_rows);
  std::vector<cv::Point2f> corners;
  const bool found = cv::findChessboardCorners(
      grey, pattern, corners,
      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK);
  if (!found) return {};
  cv::cornerSubPix(grey, corners, cv::Size(11, 11), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  return corners;
}

CalibrationResult calibrate(const std::vector<cv::Mat>& images,
                            const std::vector<std::string>& names,
                            const CalibrationOptions& options, const Progress& progress) {
  if (options.board.inner_columns < 2 || options.board.inner_rows < 2 ||
      !(options.board.square_size_m > 0.0)) {
    throw std::runtime_error(
        "calibrate-camera: board needs at least 2x2 inner corners and a "
        "positive square size");
  }
  const int flags = opencv_flags(options.model);
  CalibrationResult result;
  std::vector<std::vector<cv::Point2f>> image_points;
  std::vector<std::size_t> used;  // index into result.views
  cv::Size size;
  const int total = static_cast<int>(images.size());
  for (int i = 0; i < total; ++i) {
    ViewResult view;
    view.name = i < static_cast<int>(names.size()) ? names[i] : "image " + std::to_string(i);
    const cv::Mat& image = images[i];
    if (image.empty() || image.depth() != CV_8U) {
      view.problem = "not an 8-bit image";
    } else if (!size.empty() && image.size() != size) {
      view.problem = "size " + std::to_string(image.cols) + "x" + std::to_string(image.rows) +
                     " differs from the first image's " + std::to_string(size.width) + "x" +
                     std::to_string(size.height);
    } else {
      auto corners = find_chessboard(image, options.board);
      if (corners.empty()) {
        view.problem = "no " + std::to_string(options.board.inner_columns) + "x" +
                       std::to_string(options.board.inner_rows) + " chessboard found";
      } else {
        size = image.size();
        view.found = true;
        image_points.push_back(std::move(corners));
        used.push_back(result.views.size());
      }
    }
    result.views.push_back(view);
    if (progress) progress(result.views.back(), i, total);
  }
  if (static_cast<int>(image_points.size()) < options.min_views) {
    throw std::runtime_error("calibrate-camera: the board was found in " +
                             std::to_string(image_points.size()) + " of " + std::to_string(total) +
                             " images, at least " + std::to_string(options.min_views) + " needed");
  }

  const std::vector<std::vector<cv::Point3f>> object_points(image_points.size(),
                                                            board_points(options.board));
  cv::Mat K, distortion;
  std::vector<cv::Mat> rvecs, tvecs;
  result.rms_px = cv::calibrateCamera(
      object_points, image_points, size, K, distortion, rvecs, tvecs, flags,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  result.used_views = static_cast<int>(image_points.size());

  for (std::size_t v = 0; v < image_points.size(); ++v) {
    std::vector<cv::Point2f> projected;
    cv::projectPoints(object_points[v], rvecs[v], tvecs[v], K, distortion, projected);
    double sum = 0.0;
    for (std::size_t j = 0; j < projected.size(); ++j) {
      const cv::Point2f d = projected[j] - image_points[v][j];
      sum += d.dot(d);
    }
    result.views[used[v]].rms_px = std::sqrt(sum / static_cast<double>(projected.size()));
  }

  auto& k = result.intrinsics;
  k.width = size.width;
  k.height = size.height;
  k.fx = K.at<double>(0, 0);
  k.fy = K.at<double>(1, 1);
  k.skew = K.at<double>(0, 1);
  k.cx = K.at<double>(0, 2);
  k.cy = K.at<double>(1, 2);
  k.distortion_model = options.model;
  const int n = geometry::coefficient_count(options.model);
  k.distortion.assign(static_cast<std::size_t>(n), 0.0);
  for (int j = 0; j < n && j < static_cast<int>(distortion.total()); ++j) {
    k.distortion[static_cast<std::size_t>(j)] = distortion.at<double>(j);
  }
  return result;
}

CalibrationResult calibrate_folder(const std::string& folder, const CalibrationOptions& options,
                                   const Progress& progress) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(folder)) {
    throw std::runtime_error("calibrate-camera: '" + folder + "' is not a folder");
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && is_image_file(entry.path())) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) {
    throw std::runtime_error("calibrate-camera: no image (.png .jpg .bmp .tif .pgm) in '" + folder +
                             "'");
  }
  std::vector<cv::Mat> images;
  std::vector<std::string> names;
  for (const auto& f : files) {
    images.push_back(cv::imread(f.string(), cv::IMREAD_GRAYSCALE));
    names.push_back(f.string());
  }
  return calibrate(images, names, options, progress);
}

void save_calibration(const std::string& path, const CalibrationResult& result,
                      const std::string& camera_name) {
  geometry::save_camera_info_yaml(path, result.intrinsics, camera_name);
  std::ofstream out(path, std::ios::app);
  out << "rms_reprojection_error_px: " << result.rms_px << "\n"
      << "calibration_views: " << result.used_views << "\n";
  if (!out) throw std::runtime_error("calibrate-camera: cannot write '" + path + "'");
}

}  // namespace vigor::calibration_tool
