#include "vigor/ibvs_servo/image_goal.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "vigor/runtime/atomic_file.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/stereo/rig_calibration.hpp"

namespace vigor::ibvs_servo {

ImageGoal load_image_goal(const std::string& path) {
  const std::vector<std::string> names = stereo::camera_names_in_file(path, "cameras");
  runtime::Parameters p("image goal " + path);
  std::vector<std::vector<double>> ids(names.size()), pixels(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    p.declare("cameras." + names[i] + ".ids", ids[i], {}, "patch ids");
    p.declare("cameras." + names[i] + ".pixels", pixels[i], {}, "u v per id, px");
  }
  std::string hash;
  double taught = 0;
  p.declare("calibration_hash", hash, "", "hash of the rig calibration file");
  p.declare("taught_at_ns", taught, 0.0, "when it was taught");
  try {
    p.load_file(path);
  } catch (const runtime::ConfigError& e) {
    throw std::runtime_error(e.what());
  }
  ImageGoal goal;
  goal.calibration_hash = hash;
  goal.taught_at_ns = static_cast<std::int64_t>(taught);
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string key = "cameras." + names[i];
    if (ids[i].empty() || pixels[i].size() != 2 * ids[i].size()) {
      throw std::runtime_error(path + ": " + key + ": expected ids and two pixel coordinates per id (" +
                               std::to_string(ids[i].size()) + " ids, " +
                               std::to_string(pixels[i].size()) + " numbers)");
    }
    auto& points = goal.cameras[names[i]];
    for (std::size_t k = 0; k < ids[i].size(); ++k) {
      const double id = ids[i][k];
      if (!(id >= 1) || id != std::floor(id) || id > 64) {
        throw std::runtime_error(path + ": " + key + ".ids: " + std::to_string(id) +
                                 " is not a patch id (1..64)");
      }
      const Eigen::Vector2d px(pixels[i][2 * k], pixels[i][2 * k + 1]);
      if (!px.allFinite()) throw std::runtime_error(path + ": " + key + ".pixels: not finite");
      if (!points.emplace(static_cast<std::uint32_t>(id), px).second) {
        throw std::runtime_error(path + ": " + key + ".ids: patch " + std::to_string(int(id)) +
                                 " twice");
      }
    }
  }
  return goal;
}

void save_image_goal(const std::string& path, const ImageGoal& goal) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::Comment("Registered image goal of ibvs_servo (taught by TEACH). Written atomically.");
  out << YAML::BeginMap << YAML::Key << "cameras" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, points] : goal.cameras) {
    std::vector<double> ids, pixels;
    for (const auto& [id, px] : points) {
      ids.push_back(id);
      pixels.push_back(px.x());
      pixels.push_back(px.y());
    }
    out << YAML::Key << name << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "ids" << YAML::Value << YAML::Flow << ids;
    out << YAML::Key << "pixels" << YAML::Value << YAML::Flow << pixels;
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "calibration_hash" << YAML::Value << goal.calibration_hash;
  out << YAML::Key << "taught_at_ns" << YAML::Value << goal.taught_at_ns;
  out << YAML::EndMap;
  runtime::write_file_atomically(path, std::string(out.c_str()) + "\n", "the image goal");
}

}  // namespace vigor::ibvs_servo
