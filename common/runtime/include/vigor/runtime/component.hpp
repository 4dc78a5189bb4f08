#pragma once
// The runtime every component's main.cpp uses, so that every main is short and alike: parse the
// command line, declare and load the parameters, create the participant and the heartbeat, build
// the component, run its timers on the main thread until SIGINT/SIGTERM, tear down, exit 0.
//
//   struct MyConfig { double rate_hz; void declare(vigor::runtime::Parameters& p); };
//   class MyComponent { public: MyComponent(vigor::runtime::Context&, const MyConfig&); };
//   int main(int argc, char** argv) {
//     return vigor::runtime::component_main<MyComponent, MyConfig>(argc, argv, "my_component",
//                                                                   "What it does.");
//   }
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vigor/runtime/health.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/runtime/participant.hpp"

namespace vigor::runtime {

class Context {
 public:
  Context(Participant& participant, HealthReporter& health, std::string name);

  Participant& participant() { return participant_; }
  HealthReporter& health() { return health_; }
  const std::string& name() const { return name_; }

  // Runs `fn` every `period` on the main thread (never concurrently with other timers).
  void every(std::chrono::nanoseconds period, std::function<void()> fn);
  // Runs the timers until a stop is requested.
  void spin();

 private:
  struct Timer {
    std::chrono::nanoseconds period;
    std::function<void()> fn;
    std::chrono::steady_clock::time_point next;
  };
  Participant& participant_;
  HealthReporter& health_;
  std::string name_;
  std::vector<Timer> timers_;
};

struct CommonOptions {
  std::string name;
  std::string config_file;
  std::vector<std::string> overrides;
  bool print_config = false;
  std::string log_level = "info";
  int domain_id = -1;
  std::string dds_profiles;
};

// Runs a component; see the example above. Exit codes: 0 clean stop, 1 runtime failure,
// 2 bad command line or configuration.
int run_component(int argc, char** argv, const std::string& default_name,
                  const std::string& description,
                  const std::function<void(Parameters&)>& declare,
                  const std::function<std::shared_ptr<void>(Context&)>& build);

template <class Component, class Config>
int component_main(int argc, char** argv, const std::string& default_name,
                   const std::string& description) {
  auto config = std::make_shared<Config>();
  return run_component(
      argc, argv, default_name, description, [config](Parameters& p) { config->declare(p); },
      [config](Context& ctx) -> std::shared_ptr<void> {
        return std::make_shared<Component>(ctx, *config);
      });
}

}  // namespace vigor::runtime
