#include "vigor/goal_transfer/reference_file.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

#include "vigor/runtime/atomic_file.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/stereo/pixel_set_file.hpp"

namespace vigor::goal_transfer {
namespace {
constexpr std::uint32_t kMaxId = 1u << 20;
}

Reference load_reference(const std::string& path, const std::array<std::string, 2>& cameras) {
  runtime::Parameters p("goal transfer reference " + path);
  std::array<std::array<std::vector<double>, 2>, 2> target_ids, target_px, patch_ids, patch_px;
  for (std::size_t c = 0; c < 2; ++c) {
    const std::string key = "cameras." + cameras[c];
    p.declare(key + ".targets.ids", target_ids[c][0], {}, "target ids");
    p.declare(key + ".targets.pixels", target_px[c][0], {}, "u v per target, px");
    p.declare(key + ".effector.ids", patch_ids[c][0], {}, "control patch ids");
    p.declare(key + ".effector.pixels", patch_px[c][0], {}, "u v per patch, px");
  }
  Reference r;
  double taken = 0;
  p.declare("targets_file_hash", r.targets_file_hash, "", "hash of the targets file");
  p.declare("patches_file_hash", r.patches_file_hash, "", "hash of the patch layout file");
  p.declare("taken_at_ns", taken, 0.0, "when the reference was taken");
  try {
    p.load_file(path);
  } catch (const runtime::ConfigError& e) {
    throw std::runtime_error(e.what());
  }
  r.taken_at_ns = static_cast<std::int64_t>(taken);
  for (std::size_t c = 0; c < 2; ++c) {
    const std::string key = "cameras." + cameras[c];
    r.observation.targets[c] = stereo::pixel_set_from(path, key + ".targets", target_ids[c][0],
                                                      target_px[c][0], 0, kMaxId);
    r.observation.effector[c] =
        stereo::pixel_set_from(path, key + ".effector", patch_ids[c][0], patch_px[c][0], 1, 64);
    if (r.observation.targets[c].empty()) {
      throw std::runtime_error(path + ": " + key + ".targets: no targets");
    }
    if (r.observation.effector[c].empty()) {
      throw std::runtime_error(path + ": " + key + ".effector: no control patches");
    }
  }
  return r;
}

void save_reference(const std::string& path, const std::array<std::string, 2>& cameras,
                    const Reference& reference) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << YAML::Comment(
      "Reference of goal_transfer (vigor op teach): the detected pixels of the workpiece's targets "
      "and the effector's patches at the taught position. Written atomically.");
  out << YAML::BeginMap << YAML::Key << "cameras" << YAML::Value << YAML::BeginMap;
  for (std::size_t c = 0; c < 2; ++c) {
    out << YAML::Key << cameras[c] << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "targets" << YAML::Value;
    stereo::emit_pixel_set(out, reference.observation.targets[c]);
    out << YAML::Key << "effector" << YAML::Value;
    stereo::emit_pixel_set(out, reference.observation.effector[c]);
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
  out << YAML::Key << "targets_file_hash" << YAML::Value << reference.targets_file_hash;
  out << YAML::Key << "patches_file_hash" << YAML::Value << reference.patches_file_hash;
  out << YAML::Key << "taken_at_ns" << YAML::Value << reference.taken_at_ns;
  out << YAML::EndMap;
  runtime::write_file_atomically(path, std::string(out.c_str()) + "\n", "the reference");
}

}  // namespace vigor::goal_transfer
