#include "vigor/stereo/rig_calibration.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "vigor/geometry/se3.hpp"
#include "vigor/runtime/atomic_file.hpp"
#include "vigor/runtime/parameters.hpp"

namespace vigor::stereo {

const CameraCalibration* RigCalibration::find(const std::string& name) const {
  for (const auto& c : cameras) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

namespace {

const double kNan = std::numeric_limits<double>::quiet_NaN();

// One camera's keys, bound to Parameters so that every number is checked with its file and line.
struct CameraKeys {
  std::vector<double> image_size, intrinsics, distortion, translation, rotation, std_t, std_r,
      std_f, std_c;
  double residual = kNan, points = kNan;

  void declare(runtime::Parameters& p, const std::string& prefix) {
    p.declare(prefix + "image_size", image_size, {kNan, kNan}, "width height, px", 2);
    p.declare(prefix + "intrinsics", intrinsics, {kNan, kNan, kNan, kNan}, "fx fy cx cy, px", 4);
    p.declare(prefix + "distortion", distortion, {0, 0, 0, 0, 0}, "plumb_bob k1 k2 p1 p2 k3", 5);
    p.declare(prefix + "base_from_camera.translation", translation, {kNan, kNan, kNan}, "m", 3);
    p.declare(prefix + "base_from_camera.rotation", rotation, {kNan, kNan, kNan},
              "rotation vector, rad", 3);
    p.declare(prefix + "residual_rms_px", residual, kNan, "calibration residual, px",
              runtime::Range{0, 1e6});
    p.declare(prefix + "points", points, kNan, "correspondences used", runtime::Range{0, 1e9});
    p.declare(prefix + "std.camera_from_base_translation", std_t, {0, 0, 0}, "m", 3);
    p.declare(prefix + "std.camera_from_base_rotation", std_r, {0, 0, 0}, "rad", 3);
    p.declare(prefix + "std.focal", std_f, {0, 0}, "px", 2);
    p.declare(prefix + "std.principal_point", std_c, {0, 0}, "px", 2);
  }

  CameraCalibration get(const std::string& path, const std::string& prefix,
                        const std::string& name) const {
    auto require = [&](const std::vector<double>& v, const char* key) {
      for (double x : v) {
        if (!std::isfinite(x)) throw std::runtime_error(path + ": " + prefix + key + ": missing");
      }
    };
    require(image_size, "image_size");
    require(intrinsics, "intrinsics");
    require(translation, "base_from_camera.translation");
    require(rotation, "base_from_camera.rotation");
    require({residual}, "residual_rms_px");
    require({points}, "points");
    CameraCalibration c;
    c.name = name;
    c.intrinsics.width = static_cast<int>(image_size[0]);
    c.intrinsics.height = static_cast<int>(image_size[1]);
    c.intrinsics.fx = intrinsics[0];
    c.intrinsics.fy = intrinsics[1];
    c.intrinsics.cx = intrinsics[2];
    c.intrinsics.cy = intrinsics[3];
    c.intrinsics.distortion_model = geometry::DistortionModel::kPlumbBob;
    c.intrinsics.distortion = distortion;
    try {
      geometry::CameraModel check(c.intrinsics);
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": " + prefix + "intrinsics: " + e.what());
    }
    c.base_from_camera = geometry::from_translation_rotvec(
        {translation[0], translation[1], translation[2]}, {rotation[0], rotation[1], rotation[2]});
    c.residual_rms_px = residual;
    c.points = static_cast<int>(points);
    c.std_translation = Eigen::Vector3d(std_t[0], std_t[1], std_t[2]);
    c.std_rotation = Eigen::Vector3d(std_r[0], std_r[1], std_r[2]);
    c.std_focal = Eigen::Vector2d(std_f[0], std_f[1]);
    c.std_principal_point = Eigen::Vector2d(std_c[0], std_c[1]);
    return c;
  }
};

}  // namespace

std::vector<std::string> camera_names(const std::string& comma_separated) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= comma_separated.size()) {
    const std::size_t end = comma_separated.find(',', start);
    const std::string part =
        comma_separated.substr(start, end == std::string::npos ? end : end - start);
    if (!part.empty()) out.push_back(part);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

std::vector<std::string> camera_names_in_file(const std::string& path, const std::string& key) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot read the file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const YAML::Node cameras = root[key];
  if (!cameras || !cameras.IsMap() || cameras.size() == 0) {
    throw std::runtime_error(path + ": " + key + ": expected a map of camera names");
  }
  std::vector<std::string> names;
  for (const auto& entry : cameras) names.push_back(entry.first.as<std::string>());
  return names;
}

RigCalibration load_rig_calibration(const std::string& path) {
  // The camera names first (the keys of `cameras`), then every camera's keys through Parameters.
  const std::vector<std::string> names = camera_names_in_file(path, "cameras");
  runtime::Parameters p("rig calibration " + path);
  std::vector<CameraKeys> keys(names.size());
  for (std::size_t i = 0; i < names.size(); ++i) keys[i].declare(p, "cameras." + names[i] + ".");
  try {
    p.load_file(path);
  } catch (const runtime::ConfigError& e) {
    throw std::runtime_error(e.what());
  }
  RigCalibration rig;
  for (std::size_t i = 0; i < names.size(); ++i) {
    rig.cameras.push_back(keys[i].get(path, "cameras." + names[i] + ".", names[i]));
  }
  return rig;
}

void save_rig_calibration(const std::string& path, const RigCalibration& rig,
                          const std::string& comment) {
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  if (!comment.empty()) out << YAML::Comment(comment);
  out << YAML::BeginMap << YAML::Key << "cameras" << YAML::Value << YAML::BeginMap;
  auto list = [&](const char* key, const std::vector<double>& v) {
    out << YAML::Key << key << YAML::Value << YAML::Flow << v;
  };
  for (const auto& c : rig.cameras) {
    const auto& k = c.intrinsics;
    std::vector<double> distortion = k.distortion;
    distortion.resize(5, 0.0);
    const Eigen::Vector3d t = c.base_from_camera.translation();
    const Eigen::Vector3d r = geometry::so3_log(c.base_from_camera.rotation());
    out << YAML::Key << c.name << YAML::Value << YAML::BeginMap;
    list("image_size", {double(k.width), double(k.height)});
    list("intrinsics", {k.fx, k.fy, k.cx, k.cy});
    list("distortion", distortion);
    out << YAML::Key << "base_from_camera" << YAML::Value << YAML::BeginMap;
    list("translation", {t.x(), t.y(), t.z()});
    list("rotation", {r.x(), r.y(), r.z()});
    out << YAML::EndMap;
    out << YAML::Key << "residual_rms_px" << YAML::Value << c.residual_rms_px;
    out << YAML::Key << "points" << YAML::Value << c.points;
    out << YAML::Key << "std" << YAML::Value << YAML::BeginMap;
    list("camera_from_base_translation",
         {c.std_translation.x(), c.std_translation.y(), c.std_translation.z()});
    list("camera_from_base_rotation", {c.std_rotation.x(), c.std_rotation.y(), c.std_rotation.z()});
    list("focal", {c.std_focal.x(), c.std_focal.y()});
    list("principal_point", {c.std_principal_point.x(), c.std_principal_point.y()});
    out << YAML::EndMap << YAML::EndMap;
  }
  out << YAML::EndMap << YAML::EndMap;
  runtime::write_file_atomically(path, std::string(out.c_str()) + "\n", "the rig calibration");
}

}  // namespace vigor::stereo
