#include "vigor/camera_gige/pixel_format.hpp"

#include <array>
#include <string>

namespace vigor::camera_gige {

namespace {

// PFNC codes as in GigE Vision (Aravis' ARV_PIXEL_FORMAT_*); ROS names as in sensor_msgs.
constexpr std::array<PixelFormatInfo, 14> kFormats{{
    {"Mono8", "mono8", 0x01080001u, 1},
    {"Mono16", "mono16", 0x01100007u, 2},
    {"BayerRG8", "bayer_rggb8", 0x01080009u, 1},
    {"BayerGR8", "bayer_grbg8", 0x01080008u, 1},
    {"BayerGB8", "bayer_gbrg8", 0x0108000au, 1},
    {"BayerBG8", "bayer_bggr8", 0x0108000bu, 1},
    {"BayerRG16", "bayer_rggb16", 0x0110002fu, 2},
    {"BayerGR16", "bayer_grbg16", 0x0110002eu, 2},
    {"BayerGB16", "bayer_gbrg16", 0x01100030u, 2},
    {"BayerBG16", "bayer_bggr16", 0x01100031u, 2},
    {"RGB8", "rgb8", 0x02180014u, 3},
    {"BGR8", "bgr8", 0x02180015u, 3},
    {"RGBa8", "rgba8", 0x02200016u, 4},
    {"BGRa8", "bgra8", 0x02200017u, 4},
}};

}  // namespace

std::span<const PixelFormatInfo> supported_pixel_formats() { return kFormats; }

std::optional<PixelFormatInfo> find_pixel_format(std::string_view genicam_name) {
  // Older cameras say "RGB8Packed" for PFNC "RGB8".
  constexpr std::string_view kPacked = "Packed";
  if (genicam_name.ends_with(kPacked) && genicam_name.starts_with("RGB")) {
    genicam_name.remove_suffix(kPacked.size());
  } else if (genicam_name.ends_with(kPacked) && genicam_name.starts_with("BGR")) {
    genicam_name.remove_suffix(kPacked.size());
  }
  for (const auto& f : kFormats) {
    if (f.genicam_name == genicam_name) return f;
  }
  return std::nullopt;
}

std::optional<PixelFormatInfo> find_pixel_format(std::uint32_t pfnc_code) {
  for (const auto& f : kFormats) {
    if (f.pfnc_code == pfnc_code) return f;
  }
  return std::nullopt;
}

std::string supported_pixel_format_names() {
  std::string names;
  for (const auto& f : kFormats) {
    if (!names.empty()) names += ", ";
    names += f.genicam_name;
  }
  return names;
}

}  // namespace vigor::camera_gige
