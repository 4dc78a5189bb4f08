#pragma once
// The camera-file readers and the checks they share (private to the library): whatever the
// format, a camera is refused for the same reasons with the same words.

#include <optional>
#include <string>
#include <vector>

#include "vigor/geometry/camera_model.hpp"

namespace vigor::geometry::detail {

// ROS camera_info YAML already read into `text` (yaml-cpp); errors "<path>:<line>: <key>: ...".
CameraIntrinsics load_ros_camera_info(const std::string& path, const std::string& text);
// cv::FileStorage YAML, XML or JSON already read into `text`; errors "<path>: <key>: ...".
CameraIntrinsics load_opencv_camera_file(const std::string& path, const std::string& text);

// The ROS names: "plumb_bob", "rational_polynomial", "equidistant" (or "fisheye"), "none" (or "").
std::optional<DistortionModel> distortion_model_named(const std::string& name);
inline constexpr const char* kDistortionModelNames =
    "plumb_bob, rational_polynomial, equidistant, none";

// "expected finite numbers, entry <i> is nan" for the first NaN or infinity of `v`, "" if none.
std::string non_finite_problem(const std::vector<double>& v);

// What is wrong with K (row-major 3x3) as the camera matrix of a width x height image, "" if
// nothing. The principal point may sit off-centre (crops, shifted lenses) but not beyond half an
// image outside it: that is a K calibrated at another resolution or in other units.
std::string camera_matrix_problem(const std::vector<double>& K, int width, int height);

// What is wrong with `d` as the coefficients of `model`, "" if nothing. ROS drivers write
// plumb_bob with 4 entries (k3 = 0) and "none" with zeros, so both pass.
std::string distortion_problem(DistortionModel model, const std::vector<double>& d);

}  // namespace vigor::geometry::detail
