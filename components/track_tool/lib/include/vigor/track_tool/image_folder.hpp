#pragma once
// The image files of a folder in name order: PNG, PGM, PPM, JPEG (by extension, any case).

#include <filesystem>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace vigor::track_tool {

bool has_image_extension(const std::filesystem::path& file);
// Throws std::runtime_error if `folder` is not a readable directory.
std::vector<std::filesystem::path> list_image_files(const std::filesystem::path& folder);

// The file as 8-bit grey (colour converted, 16-bit scaled down); nullopt and `problem` set if it
// cannot be decoded.
std::optional<cv::Mat> read_gray_image(const std::filesystem::path& file, std::string& problem);

}  // namespace vigor::track_tool
