#include "vigor/runtime/component.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <iostream>
#include <thread>

#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/stop_signal.hpp"

namespace vigor::runtime {

Context::Context(Participant& participant, HealthReporter& health, std::string name)
    : participant_(participant), health_(health), name_(std::move(name)) {}

void Context::every(std::chrono::nanoseconds period, std::function<void()> fn) {
  timers_.push_back(Timer{period, std::move(fn), std::chrono::steady_clock::now() + period});
}

void Context::spin() {
  while (!StopSignal::requested()) {
    auto now = std::chrono::steady_clock::now();
    auto next = now + std::chrono::milliseconds(100);
    for (auto& t : timers_) {
      if (t.next <= now) {
        t.fn();
        // Keep the phase; after an overrun skip the missed ticks rather than bursting.
        t.next += t.period;
        if (t.next <= now) t.next = now + t.period;
      }
      next = std::min(next, t.next);
    }
    StopSignal::wait_for(next - std::chrono::steady_clock::now());
  }
}

void add_common_options(CLI::App& app, CommonOptions& o) {
  app.add_option("--name", o.name, "Instance name (participant name, health, logs)");
  app.add_option("-c,--config", o.config_file, "YAML parameter file")->check(CLI::ExistingFile);
  app.add_option("--set", o.overrides, "Override a parameter: key=value (repeatable)");
  app.add_flag("--print-config", o.print_config,
               "Print every parameter with its default and description as YAML, then exit");
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();
  app.add_option("--domain", o.domain_id, "DDS domain id (default: $VIGOR_DOMAIN_ID or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", o.dds_profiles,
                 "Fast DDS XML profiles (default: $VIGOR_DDS_PROFILES or deploy/dds/one-host.xml)");
}

int run_component(int argc, char** argv, const std::string& default_name,
                  const std::string& description,
                  const std::function<void(Parameters&)>& declare,
                  const std::function<std::shared_ptr<void>(Context&)>& build) {
  StopSignal::install();
  CLI::App app{description, default_name};
  CommonOptions options;
  options.name = default_name;
  add_common_options(app, options);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    setup_logging(options.name, options.log_level);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }

  Parameters parameters(options.name);
  try {
    declare(parameters);
    if (options.print_config) {
      std::cout << parameters.defaults_as_yaml();
      return 0;
    }
    if (!options.config_file.empty()) parameters.load_file(options.config_file);
    for (const auto& o : options.overrides) parameters.set_override(o);
  } catch (const ConfigError& e) {
    spdlog::error("configuration: {}", e.what());
    return 2;
  }
  spdlog::info("starting: {}", parameters.summary());

  try {
    Participant participant(ParticipantOptions{options.name, options.domain_id,
                                               options.dds_profiles, "vigor_participant"});
    HealthReporter health(participant, options.name);
    Context context(participant, health, options.name);
    {
      auto component = build(context);
      context.every(std::chrono::seconds(1), [&health] { health.beat(); });
      health.beat();
      context.spin();
      spdlog::info("stopping (signal {})", StopSignal::signal_number());
    }
  } catch (const ConfigError& e) {
    spdlog::error("configuration: {}", e.what());
    spdlog::shutdown();  // lines a non-blocking logger still holds are written
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    spdlog::shutdown();
    return 1;
  }
  spdlog::shutdown();
  return 0;
}

}  // namespace vigor::runtime
