// ROS camera_info YAML (as written by camera_calibration / camera_info_manager).
#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "camera_file.hpp"
#include "vigor/geometry/camera_model.hpp"

namespace vigor::geometry {

namespace {

// Error context: the file and, per node, its line.
class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& message) const {
    throw std::runtime_error(where(at) + ": " + key + ": " + message);
  }

  std::string where(const YAML::Node& n) const {
    const YAML::Mark mark = n.Mark();
    if (mark.line < 0) return path_;
    return path_ + ":" + std::to_string(mark.line + 1);
  }

  // parent[key], or an error at the parent's line naming the missing key.
  YAML::Node child(const YAML::Node& parent, const std::string& key,
                   const std::string& full_key) const {
    const YAML::Node n = parent[key];
    if (!n) fail(parent, full_key, "missing key");
    return n;
  }

  static std::string got(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list of " + std::to_string(n.size());
    if (n.IsMap()) return "a map";
    return "nothing";
  }

  int positive_int(const YAML::Node& parent, const std::string& key) const {
    const YAML::Node n = child(parent, key, key);
    int v = 0;
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "not a scalar");
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a positive integer, got " + got(n));
    }
    if (v <= 0) fail(n, key, "expected a positive integer, got " + got(n));
    return v;
  }

  // A {rows, cols, data} matrix of the given shape (cols < 0: any number of columns).
  std::vector<double> matrix(const YAML::Node& parent, const std::string& key, int rows,
                             int cols) const {
    const YAML::Node m = child(parent, key, key);
    if (!m.IsMap()) fail(m, key, "expected a map with rows, cols, data, got " + got(m));
    const int r = positive_int_or_zero(m, "rows", key + ".rows");
    const int c = positive_int_or_zero(m, "cols", key + ".cols");
    if (r != rows) {
      fail(m["rows"], key + ".rows",
           "expected " + std::to_string(rows) + ", got " + std::to_string(r));
    }
    if (cols >= 0 && c != cols) {
      fail(m["cols"], key + ".cols",
           "expected " + std::to_string(cols) + ", got " + std::to_string(c));
    }
    const YAML::Node data = child(m, "data", key + ".data");
    const size_t expected = static_cast<size_t>(r) * static_cast<size_t>(c);
    if (!data.IsSequence() || data.size() != expected) {
      fail(data, key + ".data",
           "expected a list of " + std::to_string(expected) + " numbers, got " + got(data));
    }
    std::vector<double> values;
    for (size_t i = 0; i < data.size(); ++i) {
      const YAML::Node e = data[i];
      double v = 0;
      try {
        if (!e.IsScalar()) throw YAML::Exception(e.Mark(), "not a scalar");
        v = e.as<double>();
      } catch (const YAML::Exception&) {
        fail(e, key + ".data[" + std::to_string(i) + "]", "expected a number, got " + got(e));
      }
      if (!std::isfinite(v)) {
        fail(e, key + ".data[" + std::to_string(i) + "]", "expected a finite number");
      }
      values.push_back(v);
    }
    return values;
  }

 private:
  int positive_int_or_zero(const YAML::Node& parent, const std::string& key,
                           const std::string& full_key) const {
    const YAML::Node n = child(parent, key, full_key);
    int v = -1;
    try {
      if (!n.IsScalar()) throw YAML::Exception(n.Mark(), "not a scalar");
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      fail(n, full_key, "expected an integer, got " + got(n));
    }
    if (v < 0) fail(n, full_key, "expected a non-negative integer, got " + got(n));
    return v;
  }

  std::string path_;
};

DistortionModel parse_model(const Reader& reader, const YAML::Node& n) {
  const std::string key = "distortion_model";
  if (!n.IsScalar()) reader.fail(n, key, "expected a model name, got " + Reader::got(n));
  const std::optional<DistortionModel> model = detail::distortion_model_named(n.Scalar());
  if (!model) {
    reader.fail(n, key,
                std::string("expected one of ") + detail::kDistortionModelNames + ", got '" +
                    n.Scalar() + "'");
  }
  return *model;
}

}  // namespace

namespace detail {

CameraIntrinsics load_ros_camera_info(const std::string& path, const std::string& text) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) +
                             ": YAML syntax error: " + e.msg);
  }
  const Reader reader(path);
  if (!root.IsMap()) reader.fail(root, "(top level)", "expected a map, got " + Reader::got(root));

  CameraIntrinsics k;
  k.width = reader.positive_int(root, "image_width");
  k.height = reader.positive_int(root, "image_height");

  const std::vector<double> K = reader.matrix(root, "camera_matrix", 3, 3);
  const std::string K_problem = camera_matrix_problem(K, k.width, k.height);
  if (!K_problem.empty())
    reader.fail(root["camera_matrix"]["data"], "camera_matrix.data", K_problem);
  k.fx = K[0];
  k.skew = K[1];
  k.cx = K[2];
  k.fy = K[4];
  k.cy = K[5];

  const YAML::Node model_node = reader.child(root, "distortion_model", "distortion_model");
  k.distortion_model = parse_model(reader, model_node);
  const std::vector<double> d = reader.matrix(root, "distortion_coefficients", 1, -1);
  const std::string d_problem = distortion_problem(k.distortion_model, d);
  if (!d_problem.empty()) {
    reader.fail(root["distortion_coefficients"]["data"], "distortion_coefficients.data", d_problem);
  }
  if (k.distortion_model != DistortionModel::kNone) k.distortion = d;

  // Only rectified stereo needs these, and nothing here reads them (a rig's baseline comes from
  // the rig calibration), so a monocular file may leave them out; a present one is still checked.
  struct Optional {
    const char* key;
    int cols;
    const char* default_value;
  };
  std::string defaults;
  for (const Optional& m :
       {Optional{"rectification_matrix", 3, "I"}, Optional{"projection_matrix", 4, "[K | 0]"}}) {
    if (root[m.key]) {
      reader.matrix(root, m.key, 3, m.cols);
    } else {
      defaults += std::string(defaults.empty() ? "" : ", ") + m.key + " = " + m.default_value;
    }
  }
  if (!defaults.empty()) spdlog::debug("{}: monocular defaults taken: {}", path, defaults);
  return k;
}

}  // namespace detail

void save_camera_info_yaml(const std::string& path, const CameraIntrinsics& k,
                           const std::string& camera_name) {
  auto matrix = [](YAML::Emitter& out, const char* key, int rows, int cols,
                   const std::vector<double>& data) {
    out << YAML::Key << key << YAML::Value << YAML::BeginMap;
    out << YAML::Key << "rows" << YAML::Value << rows;
    out << YAML::Key << "cols" << YAML::Value << cols;
    out << YAML::Key << "data" << YAML::Value << YAML::Flow << data;
    out << YAML::EndMap;
  };
  std::vector<double> d = k.distortion;
  d.resize(static_cast<size_t>(coefficient_count(k.distortion_model)), 0.0);

  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "image_width" << YAML::Value << k.width;
  out << YAML::Key << "image_height" << YAML::Value << k.height;
  out << YAML::Key << "camera_name" << YAML::Value << camera_name;
  matrix(out, "camera_matrix", 3, 3, {k.fx, k.skew, k.cx, 0, k.fy, k.cy, 0, 0, 1});
  out << YAML::Key << "distortion_model" << YAML::Value << to_string(k.distortion_model);
  matrix(out, "distortion_coefficients", 1, static_cast<int>(d.size()), d);
  matrix(out, "rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  matrix(out, "projection_matrix", 3, 4, {k.fx, k.skew, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0});
  out << YAML::EndMap;

  std::ofstream file(path);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  file << out.c_str() << "\n";
  if (!file) throw std::runtime_error(path + ": write failed");
}

}  // namespace vigor::geometry
