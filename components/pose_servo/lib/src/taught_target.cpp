#include "vigor/pose_servo/taught_target.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "vigor/geometry/se3.hpp"
#include "vigor/runtime/atomic_file.hpp"

namespace vigor::pose_servo {

void save_target(const std::string& path, const TaughtTarget& target) {
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  const Eigen::Matrix4d M = target.camera_from_object.matrix();
  out << YAML::Comment("Taught target of pose_servo (teaching by showing). Written atomically.");
  out << YAML::BeginMap;
  out << YAML::Key << "camera_from_object" << YAML::Comment("4x4, row-major, metres");
  out << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out << M(r, c);
  }
  out << YAML::EndSeq;
  out << YAML::Key << "taught_at_ns" << YAML::Value << target.taught_at_ns;
  out << YAML::Key << "model_hash" << YAML::Value << target.dependencies.model_hash;
  out << YAML::Key << "intrinsics" << YAML::Value << YAML::Flow << target.dependencies.intrinsics;
  out << YAML::Key << "camera_from_flange" << YAML::Value << YAML::Flow
      << target.dependencies.camera_from_flange;
  out << YAML::EndMap;

  runtime::write_file_atomically(path, std::string(out.c_str()) + "\n", "the target");
}

namespace {
std::vector<double> numbers(const YAML::Node& root, const std::string& path, const char* key,
                            size_t size) {
  const YAML::Node n = root[key];
  const std::string where = path + ":" + std::to_string(n ? n.Mark().line + 1 : 0);
  if (!n || !n.IsSequence() || (size && n.size() != size)) {
    throw std::runtime_error(where + ": " + key + ": expected a list of " +
                             (size ? std::to_string(size) + " " : "") + "numbers");
  }
  std::vector<double> v;
  for (const auto& x : n) {
    double d = 0;
    try {
      d = x.as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(where + ": " + key + ": '" + x.Scalar() + "' is not a number");
    }
    if (!std::isfinite(d)) throw std::runtime_error(where + ": " + key + ": not finite");
    v.push_back(d);
  }
  return v;
}
}  // namespace

std::optional<TaughtTarget> load_target(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw std::runtime_error(path + ": expected a map");
  TaughtTarget t;
  const auto m = numbers(root, path, "camera_from_object", 16);
  Eigen::Matrix4d M;
  for (int i = 0; i < 16; ++i) M(i / 4, i % 4) = m[i];
  t.camera_from_object.matrix() = M;
  if (!geometry::is_finite(t.camera_from_object)) {
    throw std::runtime_error(path + ": camera_from_object: not a rigid transform");
  }
  if (!root["model_hash"] || !root["model_hash"].IsScalar()) {
    throw std::runtime_error(path + ": model_hash: missing");
  }
  t.dependencies.model_hash = root["model_hash"].Scalar();
  t.dependencies.intrinsics = numbers(root, path, "intrinsics", 0);
  t.dependencies.camera_from_flange = numbers(root, path, "camera_from_flange", 6);
  if (root["taught_at_ns"]) t.taught_at_ns = root["taught_at_ns"].as<int64_t>(0);
  return t;
}

std::string dependency_mismatch(const TargetDependencies& saved, const TargetDependencies& now) {
  if (saved.model_hash != now.model_hash) {
    return "the CAD model changed since teaching (hash " + saved.model_hash + " -> " +
           now.model_hash + ")";
  }
  auto differs = [](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return true;
    for (size_t i = 0; i < a.size(); ++i) {
      if (std::abs(a[i] - b[i]) > 1e-9 * std::max(1.0, std::abs(a[i]))) return true;
    }
    return false;
  };
  if (differs(saved.intrinsics, now.intrinsics)) {
    return "the camera intrinsics changed since teaching";
  }
  if (differs(saved.camera_from_flange, now.camera_from_flange)) {
    return "the camera -> end-effector transform changed since teaching";
  }
  return "";
}

}  // namespace vigor::pose_servo
