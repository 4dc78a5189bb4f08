// `vigor topic` (run as vigor_topic): look at a running cell's DDS topics without knowing their
// C++ types: list them, echo decoded samples, measure their rate.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>

#include "commands.hpp"
#include "vigor/idl_reflect/schema.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/stop_signal.hpp"

using namespace vigor::topic_tool;

int main(int argc, char** argv) {
  vigor::runtime::StopSignal::install();
  CLI::App app{
      "List the topics of a DDS domain, print their samples decoded from the types' IDL, "
      "measure their rates.",
      "vigor topic"};
  app.require_subcommand(1);
  // Common options may come before or after the subcommand.
  app.fallthrough();
  CommonOptions common;
  app.add_option("--domain", common.domain_id, "DDS domain id (default: $VIGOR_DOMAIN_ID or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", common.dds_profiles,
                 "Fast DDS XML profiles (default: $VIGOR_DDS_PROFILES or deploy/dds/one-host.xml)");
  app.add_option("--name", common.name, "Participant name the others see")->capture_default_str();
  app.add_option("--log-level", common.log_level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();

  ListOptions list;
  auto* list_cmd = app.add_subcommand("list",
                                      "Topics with their type and number of writers and "
                                      "readers, as discovered");
  list_cmd
      ->add_option("--wait", list.wait_s,
                   "Seconds to listen to discovery before printing. A participant may answer "
                   "only at its next announcement (every 3 s by default) when this tool was "
                   "started right after another: raise it if a topic is missing")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  list_cmd->add_flag("-v,--verbose", list.verbose,
                     "Each writer and reader: participant name, QoS, GUID");
  list_cmd->add_flag("--json", list.json, "One JSON object per topic and line");

  EchoOptions echo;
  auto* echo_cmd = app.add_subcommand(
      "echo",
      "Print each sample of TOPIC as one line of compact JSON, decoded with the IDL of the "
      "topic's type. Long octet arrays are summarised as {\"length\", \"head\"} unless --full. "
      "Topics of the plain ImageFrame type work but are heavy: their 10 MB samples cannot use "
      "data sharing for a raw reader and are copied through the transport.");
  echo_cmd->add_option("topic", echo.topic, "Topic name")->required();
  echo_cmd->add_option("-n,--count", echo.count, "Exit after N samples (0: until Ctrl-C)")
      ->capture_default_str();
  echo_cmd->add_option("-f,--field", echo.field,
                       "Print only this field, e.g. header.stamp_ns, translation[2], points[0].u");
  echo_cmd->add_flag("--full", echo.full, "Print long octet arrays and sequences in full");
  echo_cmd->add_flag("--with-info", echo.with_info,
                     "Wrap each sample as {source_stamp_ns, reception_stamp_ns, value}");
  echo_cmd
      ->add_option("--idl", echo.idl_file,
                   "Self-contained IDL (cpp -P output) of a type that is not built in")
      ->check(CLI::ExistingFile);
  echo_cmd
      ->add_option("--timeout", echo.timeout_s,
                   "Give up (exit 1) if no writer appears within S seconds (0: wait forever)")
      ->check(CLI::NonNegativeNumber);

  HzOptions hz;
  auto* hz_cmd = app.add_subcommand(
      "hz",
      "Rate of TOPIC once a second: mean rate, min/max/std dev of the interval between "
      "samples over the last --window samples (as ros2 topic hz)");
  hz_cmd->add_option("topic", hz.topic, "Topic name")->required();
  hz_cmd->add_option("-w,--window", hz.window, "Intervals in the sliding window")
      ->check(CLI::Range(size_t{1}, size_t{10000000}))
      ->capture_default_str();
  hz_cmd->add_option("-n,--count", hz.count, "Exit after N reports (0: until Ctrl-C)")
      ->capture_default_str();
  hz_cmd->add_flag("--json", hz.json, "One JSON object per report");
  hz_cmd->add_flag("--source-clock", hz.source_clock,
                   "Intervals between the writer's source timestamps instead of reception times");
  hz_cmd
      ->add_option("--timeout", hz.timeout_s,
                   "Give up (exit 1) if no writer appears within S seconds (0: wait forever)")
      ->check(CLI::NonNegativeNumber);

  CLI11_PARSE(app, argc, argv);
  try {
    vigor::runtime::setup_logging("topic", common.log_level);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  try {
    if (*list_cmd) return run_list(common, list);
    if (*echo_cmd) return run_echo(common, echo);
    if (*hz_cmd) return run_hz(common, hz);
  } catch (const vigor::idl_reflect::IdlError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 2;
}
