// The experiments `vigor_experiment NAME` can run. Each experiment lives in its own file and
// registers itself with a static Registration, so adding one touches no other file.
#pragma once

#include <cmath>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace vigor::experiments {

// A named number an experiment lets its caller change (`--set name=value`), with its default
// and what it means; every one the experiment used goes into its result line.
struct Parameter {
  double value = 0;
  std::string help;
};
using Parameters = std::map<std::string, Parameter>;

struct ExperimentOptions {
  int frames = 0;  // 0: the experiment's own number
  int runs = 0;    // 0: the experiment's own number (repeated trials)
  unsigned seed = 1;
  bool json = false;
  Parameters parameters;  // the experiment's declared ones, with the caller's --set applied

  double parameter(const std::string& name) const {
    const auto it = parameters.find(name);
    if (it == parameters.end()) throw std::logic_error("undeclared experiment parameter " + name);
    return it->second.value;
  }
  nlohmann::json parameters_json() const {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [name, p] : parameters) j[name] = p.value;
    return j;
  }
};

struct Experiment {
  std::string description;
  std::function<nlohmann::json(const ExperimentOptions&)> run;
  Parameters parameters = {};  // what --set may change, with defaults
};

inline std::map<std::string, Experiment>& registry() {
  static std::map<std::string, Experiment> experiments;
  return experiments;
}

struct Registration {
  Registration(const std::string& name, Experiment e) { registry().emplace(name, std::move(e)); }
};

// Applies "name=value" to the experiment's declared parameters; an unknown name or a value that
// is not a finite number is an error naming it.
inline void apply_setting(const std::string& experiment, const std::string& setting,
                          Parameters& parameters) {
  const auto eq = setting.find('=');
  const std::string name = setting.substr(0, eq);
  const auto it = parameters.find(name);
  if (it == parameters.end()) {
    std::string known;
    for (const auto& [n, p] : parameters) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("--set " + setting + ": " + experiment + " has no parameter '" +
                                name + "' (it has: " + (known.empty() ? "none" : known) + ")");
  }
  if (eq == std::string::npos) {
    throw std::invalid_argument("--set " + setting + ": expected name=value");
  }
  const std::string text = setting.substr(eq + 1);
  size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    throw std::invalid_argument("--set " + setting + ": '" + text + "' is not a finite number");
  }
  it->second.value = value;
}

}  // namespace vigor::experiments
