// vigor-record (`vigor record`): record DDS topics into MCAP. See README.md.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <ctime>
#include <iostream>

#include "vigor/recorder/recorder.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/stop_signal.hpp"

using namespace vigor;

namespace {

std::string default_output() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  localtime_r(&now, &tm);
  char name[64];
  std::strftime(name, sizeof name, "vigor_%Y%m%d_%H%M%S.mcap", &tm);
  return name;
}

void log_report(const recorder::RecordReport& r) {
  for (const auto& t : r.topics) {
    const auto level = t.lost() + t.queue_dropped > 0 ? spdlog::level::warn : spdlog::level::info;
    spdlog::log(level, "  {} ({}): received {}, lost {} (sequence gaps {}, middleware {}), "
                "dropped {}",
                t.topic, t.type_name, t.received, t.lost(), t.sequence_gaps, t.middleware_lost,
                t.queue_dropped);
  }
  std::string files;
  for (const auto& f : r.files) files += (files.empty() ? "" : ", ") + f.string();
  spdlog::info("recorded {} messages on {} topics into {} ({:.1f} MB); lost {} samples, "
               "dropped {}",
               r.messages_written, r.topics.size(), files, static_cast<double>(r.bytes_written) / 1e6,
               r.lost(), r.dropped());
}

}  // namespace

int main(int argc, char** argv) {
  runtime::StopSignal::install();
  // Past a file size limit (ulimit -f) write() should fail with EFBIG, handled like a full disk,
  // instead of the process being killed.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "Record DDS topics into an MCAP file: each type's IDL as an omgidl schema, each sample's "
      "CDR payload as a message (log time = reception, publish time = source stamp), chunks "
      "closed at least once a second. Topics are followed as they appear. --all (the default) "
      "leaves out the plain camera/*/frame topics (10 MB per sample; a raw reader would have "
      "each copied through the transport): record the compact camera/*/image, or name the "
      "frames with --topics / add --include-frames. Stop with Ctrl-C (SIGINT) or SIGTERM.",
      "vigor record"};
  recorder::RecordOptions options;
  std::string output;
  bool all = false;
  double split_mb = 0;
  double split_s = 0;
  double duration_s = 0;
  double queue_mb = 512;
  std::string compression = "zstd";
  std::string log_level = "info";
  app.add_option("-o,--output", output, "Output file (default: vigor_<date>_<time>.mcap); with "
                 "splitting, <stem>_<n>.mcap");
  auto* all_flag = app.add_flag("-a,--all", all, "Every topic (default) but camera/*/frame");
  app.add_option("-t,--topics", options.filter.topics, "Topics or glob patterns to record")
      ->excludes(all_flag);
  app.add_option("-x,--exclude", options.filter.exclude, "Topics or glob patterns to leave out");
  app.add_flag("--include-frames", options.filter.include_plain_frames,
               "With --all, also record the plain camera/*/frame topics");
  app.add_option("--split-size", split_mb, "Start a new file after this many MB (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--split-duration", split_s, "Start a new file after this many seconds (0: never)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--compression", compression, "Chunk compression")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))
      ->capture_default_str();
  app.add_option("--duration", duration_s, "Stop after this many seconds (0: at Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--queue-mb", queue_mb,
                 "Samples waiting for the disk beyond this are dropped (and counted)")
      ->check(CLI::Range(1.0, 65536.0))
      ->capture_default_str();
  app.add_option("--domain", options.participant.domain_id,
                 "DDS domain id (default: $VIGOR_DOMAIN_ID or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", options.participant.profiles_file, "Fast DDS XML profiles");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    runtime::setup_logging("record", log_level);
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
  options.output = output.empty() ? default_output() : output;
  options.split.max_bytes = static_cast<std::uint64_t>(split_mb * 1e6);
  options.split.max_duration = std::chrono::nanoseconds(static_cast<int64_t>(split_s * 1e9));
  options.compression = mcap::parse_compression(compression);
  options.queue_bytes = static_cast<std::uint64_t>(queue_mb * 1e6);

  try {
    recorder::Recorder recorder(options);
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::nanoseconds(static_cast<int64_t>(duration_s * 1e9));
    const auto report = recorder.run([&] {
      return runtime::StopSignal::requested() ||
             (duration_s > 0 && std::chrono::steady_clock::now() >= until);
    });
    log_report(report);
    if (!report.error.empty()) {
      spdlog::error("recording stopped: {} (the file is valid up to its last chunk)",
                    report.error);
      return 1;
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
