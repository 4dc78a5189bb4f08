#pragma once
// GenICam pixel formats (PFNC names and codes) that camera_gige can publish, with the matching
// ROS sensor_msgs/Image encoding.

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

namespace vigor::camera_gige {

struct PixelFormatInfo {
  std::string_view genicam_name;  // "Mono8", "BayerRG8", ...
  std::string_view ros_encoding;  // "mono8", "bayer_rggb8", ...
  std::uint32_t pfnc_code;        // GigE Vision pixel format code (PFNC)
  int bytes_per_pixel;
};

std::span<const PixelFormatInfo> supported_pixel_formats();
std::optional<PixelFormatInfo> find_pixel_format(std::string_view genicam_name);
std::optional<PixelFormatInfo> find_pixel_format(std::uint32_t pfnc_code);
// "Mono8, Mono16, ..." for error messages.
std::string supported_pixel_format_names();

}  // namespace vigor::camera_gige
