#include "vigor/operator_tool/stored_positions.hpp"

#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>

namespace vigor::operator_tool {
namespace {

std::runtime_error error_at(const std::string& path, const YAML::Node& node,
                            const std::string& what) {
  const auto mark = node.Mark();
  return std::runtime_error(path + ":" + std::to_string(mark.line + 1) + ": " + what);
}

void check_name(const std::string& name) {
  static const std::regex valid("[A-Za-z][A-Za-z0-9_\\-]{0,63}");
  if (!std::regex_match(name, valid)) {
    throw std::runtime_error("position name '" + name +
                             "': use a letter, then letters, digits, '_' or '-' (64 at most)");
  }
}

}  // namespace

StoredPositions StoredPositions::load(const std::string& path) {
  StoredPositions s;
  if (!std::filesystem::exists(path)) return s;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (root.IsNull()) return s;
  if (!root.IsMap()) throw error_at(path, root, "expected a map with the key 'positions'");
  for (const auto& kv : root) {
    const auto key = kv.first.as<std::string>();
    if (key != "positions") throw error_at(path, kv.first, "unknown key '" + key + "'");
  }
  const YAML::Node positions = root["positions"];
  if (!positions || positions.IsNull()) return s;
  if (!positions.IsMap())
    throw error_at(path, positions, "positions: expected a map NAME: [6 numbers]");
  for (const auto& kv : positions) {
    const auto name = kv.first.as<std::string>();
    const YAML::Node& value = kv.second;
    if (!value.IsSequence() || value.size() != 6) {
      throw error_at(path, value, "positions." + name + ": expected 6 joint angles in rad");
    }
    JointPosition q{};
    for (size_t i = 0; i < 6; ++i) {
      try {
        q[i] = value[i].as<double>();
      } catch (const YAML::Exception&) {
        throw error_at(path, value[i],
                       "positions." + name + "[" + std::to_string(i) +
                           "]: expected a number, got '" + value[i].as<std::string>("") + "'");
      }
    }
    try {
      s.set(name, q);
    } catch (const std::exception& e) {
      throw error_at(path, kv.first, e.what());
    }
  }
  return s;
}

void StoredPositions::save(const std::string& path) const {
  YAML::Emitter out;
  out << YAML::BeginMap << YAML::Key << "positions" << YAML::Value << YAML::BeginMap;
  for (const auto& [name, q] : positions_) {
    out << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (double v : q) out << v;
    out << YAML::EndSeq;
  }
  out << YAML::EndMap << YAML::EndMap;
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream f(tmp);
    f << "# Joint positions stored by `vigor op store-position` (rad, joints 1..6).\n"
      << out.c_str() << "\n";
    f.flush();
    if (!f) throw std::runtime_error(tmp + ": cannot write");
  }
  std::filesystem::rename(tmp, path);
}

void StoredPositions::set(const std::string& name, const JointPosition& q) {
  check_name(name);
  for (double v : q) {
    if (!std::isfinite(v) || std::abs(v) > 7.0) {
      throw std::runtime_error("position '" + name +
                               "': joint angles must be finite and within 7 rad");
    }
  }
  positions_[name] = q;
}

const JointPosition& StoredPositions::get(const std::string& name) const {
  auto it = positions_.find(name);
  if (it == positions_.end()) {
    std::string known;
    for (const auto& [n, q] : positions_) known += (known.empty() ? "" : ", ") + n;
    throw std::runtime_error("no stored position '" + name +
                             "' (known: " + (known.empty() ? "none" : known) + ")");
  }
  return it->second;
}

std::string default_positions_file() {
  if (const char* f = std::getenv("VIGOR_POSITIONS_FILE"); f && *f) return f;
  if (const char* d = std::getenv("VIGOR_RUN_DIR"); d && *d)
    return std::string(d) + "/positions.yaml";
  return "vigor_positions.yaml";
}

}  // namespace vigor::operator_tool
