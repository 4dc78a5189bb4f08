#include "vigor/stereo/pixel_set_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

namespace vigor::stereo {

PixelSet pixel_set_from(const std::string& path, const std::string& key,
                        const std::vector<double>& ids, const std::vector<double>& pixels,
                        std::uint32_t min_id, std::uint32_t max_id) {
  if (pixels.size() != 2 * ids.size()) {
    throw std::runtime_error(path + ": " + key + ": expected two pixel coordinates per id (" +
                             std::to_string(ids.size()) + " ids, " + std::to_string(pixels.size()) +
                             " numbers)");
  }
  PixelSet out;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const double id = ids[k];
    if (!(id >= min_id && id <= max_id) || id != std::floor(id)) {
      throw std::runtime_error(path + ": " + key + ".ids: " + std::to_string(id) +
                               " is not an id (" + std::to_string(min_id) + ".." +
                               std::to_string(max_id) + ")");
    }
    const Eigen::Vector2d px(pixels[2 * k], pixels[2 * k + 1]);
    if (!px.allFinite()) {
      throw std::runtime_error(path + ": " + key + ".pixels: the point of id " +
                               std::to_string(static_cast<int>(id)) + " is not finite");
    }
    if (!out.emplace(static_cast<std::uint32_t>(id), px).second) {
      throw std::runtime_error(path + ": " + key + ".ids: " + std::to_string(static_cast<int>(id)) +
                               " twice");
    }
  }
  return out;
}

void emit_pixel_set(YAML::Emitter& out, const PixelSet& set) {
  std::vector<double> ids, pixels;
  for (const auto& [id, px] : set) {
    ids.push_back(id);
    pixels.push_back(px.x());
    pixels.push_back(px.y());
  }
  out << YAML::BeginMap;
  out << YAML::Key << "ids" << YAML::Value << YAML::Flow << ids;
  out << YAML::Key << "pixels" << YAML::Value << YAML::Flow << pixels;
  out << YAML::EndMap;
}

}  // namespace vigor::stereo
