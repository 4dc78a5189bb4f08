#include "vigor/ibvs_servo/image_goal.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <vector>

#include "vigor/runtime/atomic_file.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/stereo/pixel_set_file.hpp"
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
    if (ids[i].empty()) throw std::runtime_error(path + ": " + key + ": no points");
    goal.cameras[names[i]] = stereo::pixel_set_from(path, key, ids[i], pixels[i], 1, 64);
  }
  return goal;
}

void save_image_goal(const std::string& path, const ImageGoal& goal) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::Comment("Registered image goal of ibvs_servo (taught by TEACH). Written atomically.");
  out << YAML::BeginMap << YAML::Key << "cameras" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, points] : goal.cameras) {
    out << YAML::Key << name << YAML::Value;
    stereo::emit_pixel_set(out, points);
  }
  out << YAML::EndMap;
  out << YAML::Key << "calibration_hash" << YAML::Value << goal.calibration_hash;
  out << YAML::Key << "taught_at_ns" << YAML::Value << goal.taught_at_ns;
  out << YAML::EndMap;
  runtime::write_file_atomically(path, std::string(out.c_str()) + "\n", "the image goal");
}

}  // namespace vigor::ibvs_servo
