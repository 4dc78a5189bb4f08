#include "vigor/stereo/target_layout.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>

#include "vigor/stereo/coded_target.hpp"

namespace vigor::stereo {

const WorkpieceTarget* TargetLayout::find(int id) const {
  for (const auto& t : targets) {
    if (t.id == id) return &t;
  }
  return nullptr;
}

namespace {

std::string entry(std::size_t i) { return "targets[" + std::to_string(i) + "]"; }

std::string mm(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f mm", metres * 1e3);
  return text;
}

// The first problem, and the entry it is in (none: the radius or the list as a whole).
struct Problem {
  std::optional<std::size_t> index;
  std::string what;
};

std::optional<Problem> first_problem(const TargetLayout& layout) {
  if (!(layout.radius > 0) || !std::isfinite(layout.radius)) {
    return Problem{{}, "radius: not a positive length"};
  }
  if (layout.radius > 0.1) return Problem{{}, "radius: " + mm(layout.radius) + " is over 100 mm"};
  if (layout.targets.empty()) return Problem{{}, "targets: none"};
  const int count = static_cast<int>(valid_codes().size());
  // Two whole targets (backing disks) must not overlap.
  const double min_distance = 2 * coded_target::kBackingOuter * layout.radius;
  for (std::size_t i = 0; i < layout.targets.size(); ++i) {
    const WorkpieceTarget& t = layout.targets[i];
    if (t.id < 0 || t.id >= count) {
      return Problem{i, entry(i) + ".id: " + std::to_string(t.id) + " is no valid code (ids 0.." +
                            std::to_string(count - 1) + ")"};
    }
    if (!t.centre.allFinite()) return Problem{i, entry(i) + ".centre: not finite"};
    if (!t.normal.allFinite() || t.normal.norm() < 1e-9) {
      return Problem{i, entry(i) + ".normal: not a direction (zero or not finite)"};
    }
    for (std::size_t j = 0; j < i; ++j) {
      const WorkpieceTarget& u = layout.targets[j];
      if (u.id == t.id) {
        return Problem{i, entry(i) + ".id: " + std::to_string(t.id) + " is " + entry(j) +
                              "'s too: two targets with one code could not be told apart"};
      }
      const double d = (u.centre - t.centre).norm();
      if (d < min_distance) {
        return Problem{i, entry(i) + ".centre: " + mm(d) + " from " + entry(j) + "'s, less than " +
                              mm(min_distance) + ": the targets overlap"};
      }
    }
  }
  return std::nullopt;
}

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& at, const std::string& what) const {
    throw std::runtime_error(path_ + ":" + std::to_string(at.Mark().line + 1) + ": " + what);
  }

  double number(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key + ": not a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key + ": '" + n.Scalar() + "' is not a number");
    }
  }

  Eigen::Vector3d vector3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, key + ": not a list of 3 numbers [x, y, z]");
    return {number(n[0], key), number(n[1], key), number(n[2], key)};
  }

  // Refuses keys other than `allowed` (a typo would otherwise leave a default in place).
  void only(const YAML::Node& map, std::initializer_list<const char*> allowed,
            const std::string& where) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      bool known = false;
      for (const char* a : allowed) known = known || key == a;
      if (!known) fail(kv.first, where + key + ": unknown key");
    }
  }

  const YAML::Node required(const YAML::Node& map, const char* key,
                            const std::string& where) const {
    const YAML::Node n = map[key];
    if (!n) fail(map, where + key + ": missing");
    return n;
  }

 private:
  std::string path_;
};

}  // namespace

std::string target_layout_problem(const TargetLayout& layout) {
  const auto problem = first_problem(layout);
  return problem ? problem->what : "";
}

TargetLayout load_target_layout(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot read the file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  const Reader read(path);
  if (!root.IsMap()) read.fail(root, "not a map with the keys radius and targets");
  read.only(root, {"radius", "targets"}, "");
  TargetLayout layout;
  layout.radius = read.number(read.required(root, "radius", ""), "radius");
  const YAML::Node list = read.required(root, "targets", "");
  if (!list.IsSequence()) read.fail(list, "targets: not a list");
  std::vector<YAML::Node> nodes;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node t = list[i];
    const std::string where = entry(i) + ".";
    if (!t.IsMap()) read.fail(t, entry(i) + ": not a map {id, centre, normal}");
    read.only(t, {"id", "centre", "normal"}, where);
    WorkpieceTarget target;
    const YAML::Node id = read.required(t, "id", where);
    const double id_value = read.number(id, where + "id");
    if (id_value != std::floor(id_value) || std::abs(id_value) > 1e6) {
      read.fail(id, where + "id: not an integer");
    }
    target.id = static_cast<int>(id_value);
    target.centre = read.vector3(read.required(t, "centre", where), where + "centre");
    target.normal = read.vector3(read.required(t, "normal", where), where + "normal");
    layout.targets.push_back(target);
    nodes.push_back(t);
  }
  if (const auto problem = first_problem(layout)) {
    read.fail(problem->index ? nodes[*problem->index] : root, problem->what);
  }
  for (auto& t : layout.targets) t.normal.normalize();
  return layout;
}

}  // namespace vigor::stereo
