#include "vigor/launch/launch_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "vigor/runtime/parameters.hpp"

namespace vigor::launch {

using vigor::runtime::ConfigError;

namespace {

struct Ctx {
  std::string file;
  std::string launch_dir;
  std::string bin_dir;
  std::string where(const YAML::Node& n) const {
    return n.Mark().line >= 0 ? file + ":" + std::to_string(n.Mark().line + 1) : file;
  }
};

[[noreturn]] void fail(const Ctx& c, const YAML::Node& n, const std::string& key,
                       const std::string& what) {
  throw ConfigError(c.where(n) + ": " + key + ": " + what);
}

std::string substitute(const Ctx& c, const YAML::Node& n, const std::string& key,
                       const std::string& in) {
  std::string out;
  for (size_t i = 0; i < in.size();) {
    if (in.compare(i, 2, "${") == 0) {
      const auto end = in.find('}', i);
      if (end == std::string::npos) fail(c, n, key, "unterminated ${ in '" + in + "'");
      std::string var = in.substr(i + 2, end - i - 2);
      std::optional<std::string> fallback;  // ${VAR:-default}
      if (const auto dash = var.find(":-"); dash != std::string::npos) {
        fallback = var.substr(dash + 2);
        var = var.substr(0, dash);
      }
      if (var == "LAUNCH_DIR") {
        out += c.launch_dir;
      } else if (var == "BIN_DIR") {
        out += c.bin_dir;
      } else if (const char* v = std::getenv(var.c_str()); v && *v) {
        out += v;
      } else if (fallback) {
        out += *fallback;
      } else {
        fail(c, n, key, "${" + var + "} is not set in the environment");
      }
      i = end + 1;
    } else {
      out += in[i++];
    }
  }
  return out;
}

std::string scalar(const Ctx& c, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(c, n, key, "expected a string");
  return substitute(c, n, key, n.Scalar());
}

bool boolean(const Ctx& c, const YAML::Node& n, const std::string& key) {
  if (n.IsScalar() && (n.Scalar() == "true" || n.Scalar() == "false")) return n.Scalar() == "true";
  fail(c, n, key, "expected true or false");
}

double number(const Ctx& c, const YAML::Node& n, const std::string& key, double lo, double hi) {
  try {
    const double v = n.as<double>();
    if (v >= lo && v <= hi) return v;
  } catch (const YAML::Exception&) {
  }
  std::ostringstream range;
  range << "expected a number in [" << lo << ", " << hi << "]";
  fail(c, n, key, range.str());
}

std::map<std::string, std::string> env_map(const Ctx& c, const YAML::Node& n,
                                           const std::string& key) {
  if (!n.IsMap()) fail(c, n, key, "expected a map of NAME: value");
  std::map<std::string, std::string> out;
  for (const auto& kv : n) out[kv.first.Scalar()] = scalar(c, kv.second, key + "." + kv.first.Scalar());
  return out;
}

void check_keys(const Ctx& c, const YAML::Node& map, const std::set<std::string>& known,
                const std::string& context) {
  for (const auto& kv : map) {
    if (!known.count(kv.first.Scalar())) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      fail(c, kv.first, context + kv.first.Scalar(), "unknown key (known: " + list + ")");
    }
  }
}

ProcessEntry parse_process(const Ctx& c, const YAML::Node& n, size_t index) {
  const std::string ctx = "processes[" + std::to_string(index) + "].";
  if (!n.IsMap()) fail(c, n, ctx, "expected a map");
  check_keys(c, n,
             {"name", "command", "args", "env", "required", "completes_launch", "pass_name",
              "restart", "max_restarts", "ready", "ready_timeout_s", "start_delay_s",
              "realtime_priority"},
             ctx);
  ProcessEntry p;
  p.line = n.Mark().line + 1;
  if (!n["name"]) fail(c, n, ctx + "name", "missing");
  p.name = scalar(c, n["name"], ctx + "name");
  if (p.name.empty() || p.name.find_first_of(" /\t") != std::string::npos) {
    fail(c, n["name"], ctx + "name", "expected a name without spaces or slashes");
  }
  if (!n["command"]) fail(c, n, ctx + "command", "missing");
  p.command = scalar(c, n["command"], ctx + "command");
  if (const auto a = n["args"]) {
    if (!a.IsSequence()) fail(c, a, ctx + "args", "expected a list of strings");
    for (const auto& item : a) p.args.push_back(scalar(c, item, ctx + "args"));
  }
  if (const auto e = n["env"]) p.env = env_map(c, e, ctx + "env");
  if (const auto v = n["required"]) p.required = boolean(c, v, ctx + "required");
  if (const auto v = n["completes_launch"]) p.completes_launch = boolean(c, v, ctx + "completes_launch");
  if (const auto v = n["pass_name"]) p.pass_name = boolean(c, v, ctx + "pass_name");
  if (const auto v = n["restart"]) {
    const std::string s = v.IsScalar() ? v.Scalar() : "";
    if (s == "never") {
      p.restart = RestartPolicy::kNever;
    } else if (s == "on-failure") {
      p.restart = RestartPolicy::kOnFailure;
    } else if (s == "always") {
      p.restart = RestartPolicy::kAlways;
    } else {
      fail(c, v, ctx + "restart", "expected never, on-failure or always");
    }
  }
  if (const auto v = n["realtime_priority"]) {
    p.realtime_priority = static_cast<int>(number(c, v, ctx + "realtime_priority", 0, 99));
  }
  if (const auto v = n["max_restarts"]) p.max_restarts = static_cast<int>(number(c, v, ctx + "max_restarts", 0, 1000));
  if (const auto v = n["ready"]) {
    const std::string s = v.IsScalar() ? v.Scalar() : "";
    if (s == "heartbeat") {
      p.ready = Readiness::kHeartbeat;
    } else if (s == "started") {
      p.ready = Readiness::kStarted;
    } else {
      fail(c, v, ctx + "ready", "expected heartbeat or started");
    }
  }
  if (const auto v = n["ready_timeout_s"]) p.ready_timeout_s = number(c, v, ctx + "ready_timeout_s", 0.1, 600);
  if (const auto v = n["start_delay_s"]) p.start_delay_s = number(c, v, ctx + "start_delay_s", 0, 600);
  if (p.restart != RestartPolicy::kNever && p.completes_launch) {
    fail(c, n, ctx + "restart", "a process that completes the launch cannot be restarted");
  }
  return p;
}

LaunchFile load(const std::string& path, const std::string& bin_dir,
                std::vector<std::string>& including);

// `include: [a.yaml, ...]`, relative to the including file: their processes come first, in order,
// as if the files had been given before this one on the command line.
void load_includes(const Ctx& c, const YAML::Node& list, LaunchFile& lf,
                   std::vector<std::string>& including) {
  if (!list.IsSequence()) fail(c, list, "include", "expected a list of launch files");
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string key = "include[" + std::to_string(i) + "]";
    const std::filesystem::path rel = substitute(c, list[i], key, scalar(c, list[i], key));
    const std::string path = (rel.is_absolute() ? rel : c.launch_dir / rel).lexically_normal();
    if (!std::filesystem::exists(path)) fail(c, list[i], key, "'" + path + "' does not exist");
    const std::string canonical = std::filesystem::canonical(path).string();
    for (const auto& f : including) {
      if (f == canonical) fail(c, list[i], key, "'" + path + "' includes itself");
    }
    const std::string name = lf.name;  // append() joins the names; an include keeps this one
    append(lf, load(path, c.bin_dir, including));
    lf.name = name;
  }
}

LaunchFile load(const std::string& path, const std::string& bin_dir,
                std::vector<std::string>& including) {
  Ctx c{path, std::filesystem::absolute(path).parent_path().string(), bin_dir};
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the launch file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ConfigError(path + ": expected a map with a 'processes' list");
  check_keys(c, root, {"name", "domain", "include", "env", "processes"}, "");
  LaunchFile lf;
  lf.path = path;
  lf.name = root["name"] ? scalar(c, root["name"], "name")
                         : std::filesystem::path(path).stem().string();
  if (const auto inc = root["include"]) {
    including.push_back(std::filesystem::canonical(path).string());
    load_includes(c, inc, lf, including);
    including.pop_back();
  }
  const std::optional<int> included_domain = lf.domain_id;
  if (const auto d = root["domain"]) {
    lf.domain_id = static_cast<int>(number(c, d, "domain", 0, 232));
    if (included_domain && *included_domain != *lf.domain_id) {
      fail(c, d, "domain", "differs from the included files' " + std::to_string(*included_domain));
    }
  }
  if (const auto e = root["env"]) {
    for (const auto& [k, v] : env_map(c, e, "env")) lf.env[k] = v;
  }
  const auto procs = root["processes"];
  if (!procs && !lf.processes.empty()) return lf;  // only includes
  if (!procs || !procs.IsSequence() || procs.size() == 0) {
    throw ConfigError(path + ": processes: expected a non-empty list");
  }
  std::set<std::string> names;
  for (const auto& p : lf.processes) names.insert(p.name);
  for (size_t i = 0; i < procs.size(); ++i) {
    auto p = parse_process(c, procs[i], i);
    if (!names.insert(p.name).second) {
      fail(c, procs[i], "processes[" + std::to_string(i) + "].name", "'" + p.name + "' used twice");
    }
    lf.processes.push_back(std::move(p));
  }
  return lf;
}

}  // namespace

LaunchFile load_launch_file(const std::string& path, const std::string& bin_dir) {
  std::vector<std::string> including;
  return load(path, bin_dir, including);
}

void append(LaunchFile& into, const LaunchFile& more) {
  if (more.domain_id && into.domain_id && *more.domain_id != *into.domain_id) {
    throw ConfigError(more.path + ": domain " + std::to_string(*more.domain_id) + " differs from " +
                      into.path + "'s " + std::to_string(*into.domain_id));
  }
  if (!into.domain_id) into.domain_id = more.domain_id;
  for (const auto& [k, v] : more.env) into.env[k] = v;
  for (const auto& p : more.processes) {
    for (const auto& q : into.processes) {
      if (q.name == p.name) {
        throw ConfigError(more.path + ":" + std::to_string(p.line) + ": process '" + p.name +
                          "' is already in " + into.path);
      }
    }
    into.processes.push_back(p);
  }
  into.name += "+" + more.name;
}

}  // namespace vigor::launch
