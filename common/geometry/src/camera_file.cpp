// One entry for every camera file: the format is told by the content, since calibration tools
// name their output .yml, .yaml, .xml or nothing at all.
#include "camera_file.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include "vigor/geometry/camera_model.hpp"

namespace vigor::geometry {

namespace {

enum class Format { kRos, kOpenCv };

Format format_of(const std::string& text) {
  size_t start = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;  // a UTF-8 byte-order mark
  start = text.find_first_not_of(" \t\r\n", start);
  if (start == std::string::npos) return Format::kRos;  // empty: the ROS reader says so
  const std::string_view head = std::string_view(text).substr(start);
  // OpenCV writes "%YAML:1.0", which yaml-cpp refuses; a YAML 1.x directive is "%YAML 1.x".
  if (head.starts_with("%YAML:")) return Format::kOpenCv;
  if (head.starts_with("<")) return Format::kOpenCv;  // <?xml ...><opencv_storage>
  if (head.starts_with("{")) {
    // JSON is YAML too: only OpenCV's JSON tags its matrices.
    return text.find("\"opencv-matrix\"") != std::string::npos ? Format::kOpenCv : Format::kRos;
  }
  // A FileStorage YAML whose first line was dropped (the OpenCV reader puts it back).
  if (text.find("!!opencv-matrix") != std::string::npos) return Format::kOpenCv;
  return Format::kRos;
}

}  // namespace

CameraIntrinsics load_camera_info_yaml(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open camera file");
  std::ostringstream buffer;
  buffer << file.rdbuf();
  const std::string text = buffer.str();
  if (format_of(text) == Format::kOpenCv) return detail::load_opencv_camera_file(path, text);
  return detail::load_ros_camera_info(path, text);
}

}  // namespace vigor::geometry
