// vigor_play (`vigor play FILE`): republish an MCAP recording onto DDS. See README.md.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <vigor/mcap/errors.hpp>

#include "vigor/recorder/player.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/stop_signal.hpp"

using namespace vigor;

int main(int argc, char** argv) {
  runtime::StopSignal::install();
  CLI::App app{
      "Republish an MCAP recording onto DDS with its timing (log-time deltas / --rate), QoS "
      "(channel metadata) and source stamps. Robot commands (robot/cmd_screw, operator/command, "
      "VelocityScrew, OperatorCommand) are left out unless --allow-commands, and even then "
      "refused while a robot_gateway listens unless --force. Exit codes: 0 done, 1 failure, "
      "2 bad usage or command topics refused, 3 refused because a gateway is live. --lockstep "
      "feeds a tracker one image at a time: each image (camera/<id>/image, frames if recorded) "
      "goes out once the tracker published a TrackedPose whose image_seq is the previous "
      "image's header.seq (or after --lockstep-timeout: a miss); other topics go out in recorded "
      "order between the images.",
      "vigor play"};
  recorder::PlayOptions options;
  std::string file;
  std::vector<std::string> remaps;
  double wait_s = 2.0;
  double lockstep_timeout_s = 2.0;
  std::string log_level = "info";
  app.add_option("file", file, "MCAP recording")->required()->check(CLI::ExistingFile);
  app.add_option("-r,--rate", options.rate, "Speed factor")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("-l,--loop", options.loop, "Start again at the end");
  app.add_option("-t,--topics", options.topics, "Recorded topics or glob patterns to play");
  app.add_option("--start-offset", options.start_offset_s, "Skip the first S seconds")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--remap", remaps, "Publish RECORDED topic as PUBLISHED: RECORDED:=PUBLISHED");
  app.add_flag("--allow-commands", options.allow_commands,
               "Also republish robot commands (never while a robot_gateway listens)");
  app.add_flag("--force", options.force,
               "With --allow-commands: republish commands even while a robot_gateway listens");
  app.add_option("--wait-for-readers", wait_s,
                 "Before the first message, wait up to S seconds for every topic to have a reader")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  auto* lockstep = app.add_flag(
      "--lockstep", options.lockstep,
      "Publish each image only once the tracker answered the previous one (ignores the timing)");
  app.add_option("--lockstep-timeout", lockstep_timeout_s,
                 "Lockstep: go on (and count a miss) after S seconds without an answer")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->needs(lockstep);
  app.add_option("--lockstep-answer", options.lockstep_answer_topic,
                 "Lockstep: the tracker's TrackedPose topic (not played from the file)")
      ->capture_default_str()
      ->needs(lockstep);
  app.add_option("--domain", options.participant.domain_id,
                 "DDS domain id (default: $VIGOR_DOMAIN_ID or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", options.participant.profiles_file, "Fast DDS XML profiles");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    runtime::setup_logging("play", log_level);
    options.file = file;
    options.wait_for_readers = std::chrono::milliseconds(static_cast<int64_t>(wait_s * 1000));
    options.lockstep_timeout =
        std::chrono::milliseconds(static_cast<int64_t>(lockstep_timeout_s * 1000));
    for (const auto& r : remaps) options.remap.insert(recorder::parse_remap(r));
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  if (options.force && !options.allow_commands) {
    std::cerr << "--force needs --allow-commands\n";
    return 2;
  }
  try {
    const auto report = recorder::play(options, [] { return runtime::StopSignal::requested(); });
    spdlog::info("published {} messages on {} topics ({} passes){}", report.published,
                 report.plan.channels.size(), report.passes,
                 report.failed ? fmt::format(", {} writes failed", report.failed) : "");
    if (options.lockstep) {
      spdlog::info("lockstep: {} images answered, {} missed (no answer within {:.1f} s)",
                   report.lockstep_answered, report.lockstep_missed, lockstep_timeout_s);
    }
    return report.failed ? 1 : 0;
  } catch (const recorder::PlayRefused& e) {
    spdlog::error("{}", e.what());
    return e.exit_code();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
