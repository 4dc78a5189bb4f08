// `vigor_experiment NAME --json`: runs one registered experiment and prints one JSON object per
// result line (the system figures of docs/results.md).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "experiment_registry.hpp"

using namespace vigor::experiments;

int main(int argc, char** argv) {
  std::string names_help;
  std::vector<std::string> names;
  for (const auto& [name, e] : registry()) {
    names.push_back(name);
    names_help += "\n  " + name + ": " + e.description;
    for (const auto& [parameter, p] : e.parameters) {
      names_help +=
          "\n      --set " + parameter + "=" + nlohmann::json(p.value).dump() + "  " + p.help;
    }
  }
  CLI::App app{"Experiments on the simulated cell; one JSON object per result line." + names_help,
               "vigor_experiment"};
  std::string name;
  ExperimentOptions options;
  std::string log_level = "warn";
  std::vector<std::string> settings;
  app.add_option("name", name, "Experiment")->required()->check(CLI::IsMember(names));
  app.add_flag("--json", options.json, "JSON output (the only format; accepted for scripts)");
  app.add_option("--frames", options.frames, "Number of frames instead of the experiment's own")
      ->check(CLI::PositiveNumber);
  app.add_option("--runs", options.runs, "Number of trials instead of the experiment's own")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", options.seed, "Random seed")->capture_default_str();
  app.add_option("--set", settings, "name=value: change one of the experiment's parameters");
  app.add_option("--log-level", log_level, "spdlog level")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // Logs go to stderr: stdout carries the result lines only, for scripts.
  spdlog::set_default_logger(spdlog::stderr_color_mt("vigor_experiment"));
  spdlog::set_level(spdlog::level::from_str(log_level));
  try {
    options.parameters = registry().at(name).parameters;
    for (const std::string& s : settings) apply_setting(name, s, options.parameters);
  } catch (const std::exception& e) {
    std::cerr << "vigor_experiment: " << e.what() << "\n";
    return 2;
  }
  try {
    const nlohmann::json result = registry().at(name).run(options);
    if (result.is_array()) {
      for (const auto& line : result) std::cout << line.dump() << std::endl;
    } else {
      std::cout << result.dump() << std::endl;
    }
  } catch (const std::exception& e) {
    std::cerr << "vigor_experiment " << name << ": " << e.what() << "\n";
    return 1;
  }
  return 0;
}
