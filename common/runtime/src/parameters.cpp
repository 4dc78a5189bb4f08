#include "vigor/runtime/parameters.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace vigor::runtime {

struct Parameters::Entry {
  std::string key;
  std::string description;
  std::string expected;  // human words for the type and range, used in errors and docs
  std::function<void(const YAML::Node&, const std::string& where)> set;
  std::function<std::string()> current;
};

namespace {

std::string range_words(const Range& r) {
  std::ostringstream s;
  if (r.min && r.max) {
    s << " in [" << *r.min << ", " << *r.max << "]";
  } else if (r.min) {
    s << " >= " << *r.min;
  } else if (r.max) {
    s << " <= " << *r.max;
  }
  return s.str();
}

[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& expected,
                       const YAML::Node& node) {
  std::string got = "a map or list";
  if (node.IsScalar()) got = "'" + node.Scalar() + "'";
  if (node.IsNull()) got = "nothing";
  throw ConfigError(where + ": " + key + ": expected " + expected + ", got " + got);
}

double as_finite_number(const YAML::Node& n, const std::string& where, const std::string& key,
                        const std::string& expected) {
  if (!n.IsScalar()) fail(where, key, expected, n);
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(where, key, expected, n);
  }
  if (!std::isfinite(v)) fail(where, key, expected, n);
  return v;
}

void check_range(double v, const Range& r, const std::string& where, const std::string& key,
                 const std::string& expected, const YAML::Node& n) {
  if ((r.min && v < *r.min) || (r.max && v > *r.max)) fail(where, key, expected, n);
}

std::string where_of(const std::string& origin, const YAML::Node& n) {
  const auto mark = n.Mark();
  if (mark.line < 0) return origin;
  return origin + ":" + std::to_string(mark.line + 1);
}

std::string format_double(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

// Flattens nested maps into dotted keys, remembering each leaf's node for its line number.
void flatten(const YAML::Node& node, const std::string& prefix,
             std::vector<std::pair<std::string, YAML::Node>>& out) {
  for (const auto& kv : node) {
    const std::string key = prefix.empty() ? kv.first.Scalar() : prefix + "." + kv.first.Scalar();
    if (kv.second.IsMap()) {
      flatten(kv.second, key, out);
    } else {
      out.emplace_back(key, kv.second);
    }
  }
}

}  // namespace

Parameters::Parameters(std::string owner) : owner_(std::move(owner)) {}
Parameters::~Parameters() = default;
Parameters::Parameters(Parameters&&) noexcept = default;
Parameters& Parameters::operator=(Parameters&&) noexcept = default;

Parameters::Entry& Parameters::add(const std::string& key, std::string description) {
  if (find(key)) throw std::logic_error(owner_ + ": parameter '" + key + "' declared twice");
  entries_.push_back(Entry{key, std::move(description), {}, {}, {}});
  return entries_.back();
}

Parameters::Entry* Parameters::find(const std::string& key) {
  for (auto& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

void Parameters::declare(const std::string& key, double& target, double default_value,
                         std::string description, Range range) {
  target = default_value;
  auto& e = add(key, std::move(description));
  e.expected = "a number" + range_words(range);
  e.set = [&target, range, key, expected = e.expected](const YAML::Node& n, const std::string& w) {
    const double v = as_finite_number(n, w, key, expected);
    check_range(v, range, w, key, expected, n);
    target = v;
  };
  e.current = [&target] { return format_double(target); };
}

void Parameters::declare(const std::string& key, int& target, int default_value,
                         std::string description, Range range) {
  target = default_value;
  auto& e = add(key, std::move(description));
  e.expected = "an integer" + range_words(range);
  e.set = [&target, range, key, expected = e.expected](const YAML::Node& n, const std::string& w) {
    const double v = as_finite_number(n, w, key, expected);
    if (v != std::floor(v) || std::fabs(v) > 2e9) fail(w, key, expected, n);
    check_range(v, range, w, key, expected, n);
    target = static_cast<int>(v);
  };
  e.current = [&target] { return std::to_string(target); };
}

void Parameters::declare(const std::string& key, bool& target, bool default_value,
                         std::string description) {
  target = default_value;
  auto& e = add(key, std::move(description));
  e.expected = "true or false";
  e.set = [&target, key, expected = e.expected](const YAML::Node& n, const std::string& w) {
    if (!n.IsScalar()) fail(w, key, expected, n);
    const std::string s = n.Scalar();
    if (s == "true" || s == "True") {
      target = true;
    } else if (s == "false" || s == "False") {
      target = false;
    } else {
      fail(w, key, expected, n);
    }
  };
  e.current = [&target] { return std::string(target ? "true" : "false"); };
}

void Parameters::declare(const std::string& key, std::string& target, std::string default_value,
                         std::string description, std::vector<std::string> allowed) {
  target = std::move(default_value);
  auto& e = add(key, std::move(description));
  e.expected = "a string";
  if (!allowed.empty()) {
    e.expected = "one of";
    for (const auto& a : allowed) e.expected += " '" + a + "'";
  }
  e.set = [&target, allowed, key, expected = e.expected](const YAML::Node& n,
                                                         const std::string& w) {
    if (!n.IsScalar()) fail(w, key, expected, n);
    const std::string s = n.Scalar();
    if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
      fail(w, key, expected, n);
    }
    target = s;
  };
  e.current = [&target] { return "\"" + target + "\""; };
}

void Parameters::declare(const std::string& key, std::vector<double>& target,
                         std::vector<double> default_value, std::string description, size_t size,
                         Range range) {
  target = std::move(default_value);
  auto& e = add(key, std::move(description));
  e.expected = size > 0 ? "a list of " + std::to_string(size) + " numbers" : "a list of numbers";
  e.expected += range_words(range);
  e.set = [&target, size, range, key, expected = e.expected](const YAML::Node& n,
                                                             const std::string& w) {
    if (!n.IsSequence() || (size > 0 && n.size() != size)) fail(w, key, expected, n);
    std::vector<double> values;
    for (const auto& item : n) {
      const double v = as_finite_number(item, w, key, expected);
      check_range(v, range, w, key, expected, item);
      values.push_back(v);
    }
    target = std::move(values);
  };
  e.current = [&target] {
    std::string s = "[";
    for (size_t i = 0; i < target.size(); ++i) s += (i ? ", " : "") + format_double(target[i]);
    return s + "]";
  };
}

void Parameters::apply(const std::string& key, const void* yaml_node, const std::string& where) {
  const auto& node = *static_cast<const YAML::Node*>(yaml_node);
  Entry* e = find(key);
  if (!e) {
    throw ConfigError(where + ": " + key + ": unknown key for " + owner_ +
                      " (print the known keys with --print-config)");
  }
  e->set(node, where);
}

void Parameters::load_string(const std::string& yaml_text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& ex) {
    throw ConfigError(origin + ":" + std::to_string(ex.mark.line + 1) +
                      ": not valid YAML: " + ex.msg);
  }
  if (root.IsNull()) return;  // an empty file keeps every default
  if (!root.IsMap()) throw ConfigError(origin + ": expected a YAML map of parameters");
  std::vector<std::pair<std::string, YAML::Node>> leaves;
  flatten(root, "", leaves);
  for (const auto& [key, node] : leaves) apply(key, &node, where_of(origin, node));
}

void Parameters::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open the config file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  load_string(buffer.str(), path);
}

void Parameters::set_override(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key=value");
  }
  const std::string key = assignment.substr(0, eq);
  YAML::Node node;
  try {
    node = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::ParserException& ex) {
    throw ConfigError("--set " + assignment + ": value is not valid YAML: " + ex.msg);
  }
  apply(key, &node, "--set");
}

std::string Parameters::defaults_as_yaml() const {
  // Emits dotted keys as nested maps, in declaration order, each preceded by its description.
  std::ostringstream out;
  out << "# Parameters of " << owner_ << " with their defaults.\n";
  std::vector<std::string> open;  // currently open map path
  for (const auto& e : entries_) {
    std::vector<std::string> parts;
    std::stringstream ks(e.key);
    for (std::string p; std::getline(ks, p, '.');) parts.push_back(p);
    size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) {
      ++common;
    }
    open.resize(common);
    for (size_t i = common; i + 1 < parts.size(); ++i) {
      out << std::string(2 * i, ' ') << parts[i] << ":\n";
      open.push_back(parts[i]);
    }
    const std::string indent(2 * (parts.size() - 1), ' ');
    out << indent << "# " << e.description << " (" << e.expected << ")\n";
    out << indent << parts.back() << ": " << e.current() << "\n";
  }
  return out.str();
}

std::string Parameters::summary() const {
  std::string s;
  for (const auto& e : entries_) s += e.key + "=" + e.current() + " ";
  return s;
}

}  // namespace vigor::runtime
