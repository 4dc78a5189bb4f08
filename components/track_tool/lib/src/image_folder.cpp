#include "vigor/track_tool/image_folder.hpp"

#include <algorithm>
#include <cctype>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <system_error>

namespace vigor::track_tool {

namespace fs = std::filesystem;

bool has_image_extension(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".png" || ext == ".pgm" || ext == ".ppm" || ext == ".jpg" || ext == ".jpeg";
}

std::vector<fs::path> list_image_files(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw std::runtime_error(folder.string() + ": not a directory (--images)");
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && has_image_extension(entry.path())) files.push_back(entry.path());
  }
  if (ec) throw std::runtime_error(folder.string() + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename() < b.filename(); });
  return files;
}

std::optional<cv::Mat> read_gray_image(const fs::path& file, std::string& problem) {
  cv::Mat raw;
  try {
    raw = cv::imread(file.string(), cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  } catch (const cv::Exception& e) {
    problem = "cannot decode " + file.filename().string() + ": " + e.what();
    return std::nullopt;
  }
  if (raw.empty()) {
    problem = "cannot decode " + file.filename().string() + " as an image";
    return std::nullopt;
  }
  cv::Mat gray = raw;
  if (raw.channels() == 3) cv::cvtColor(raw, gray, cv::COLOR_BGR2GRAY);
  if (raw.channels() == 4) cv::cvtColor(raw, gray, cv::COLOR_BGRA2GRAY);
  if (gray.depth() == CV_16U) gray.convertTo(gray, CV_8U, 1.0 / 257.0);
  if (gray.type() != CV_8UC1) {
    problem = file.filename().string() + ": unsupported pixel format (type " +
              std::to_string(raw.type()) + ")";
    return std::nullopt;
  }
  return gray;
}

}  // namespace vigor::track_tool
