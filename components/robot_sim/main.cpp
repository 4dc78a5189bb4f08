// robot_sim: the simulated RX90 controller (VME side). Parse, build, run until SIGINT/SIGTERM.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <iostream>
#include <sstream>

#include "vigor/robot_sim/controller_server.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// "a,b,c,d,e,f" (rad) as the YAML list `initial_joints` takes.
std::string joints_override(const std::string& csv) { return "initial_joints=[" + csv + "]"; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"robot_sim: simulated Staubli RX90 controller speaking the VIGOR controller link"};
  std::string config_file, log_level = "info", initial_joints;
  std::vector<std::string> overrides;
  bool print_config = false;
  app.add_option("--config", config_file, "YAML parameter file")->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override a parameter: key=value (repeatable)");
  app.add_option("--initial-joints", initial_joints, "start joints, rad: q1,q2,q3,q4,q5,q6");
  app.add_flag("--print-config", print_config, "print every parameter with its default and exit");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::from_str(log_level));

  vigor::robot_sim::SimParameters sim;
  vigor::runtime::Parameters params("robot_sim");
  sim.declare(params);
  if (print_config) {
    std::cout << params.defaults_as_yaml();
    return 0;
  }
  try {
    if (!config_file.empty()) params.load_file(config_file);
    for (const auto& o : overrides) params.set_override(o);
    if (!initial_joints.empty()) params.set_override(joints_override(initial_joints));
    spdlog::info("robot_sim parameters: {}", params.summary());
    vigor::robot_sim::ControllerServer server(sim);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    server.run(g_stop);
  } catch (const std::exception& e) {
    spdlog::error("robot_sim: {}", e.what());
    return 1;
  }
  return 0;
}
