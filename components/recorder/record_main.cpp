// vigor_record (`vigor record`): record DDS topics into MCAP. See README.md.
#include <pthread.h>
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <ctime>
#include <iostream>
#include <thread>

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
    spdlog::log(level,
                "  {} ({}): received {}, lost {} (sequence gaps {}, middleware {}), "
                "dropped {}",
                t.topic, t.type_name, t.received, t.lost(), t.sequence_gaps, t.middleware_lost,
                t.queue_dropped);
  }
  std::string files;
  for (const auto& f : r.files) files += (files.empty() ? "" : ", ") + f.string();
  if (files.empty()) files = "no file (no snapshot was asked for)";
  spdlog::info(
      "recorded {} messages on {} topics into {} ({:.1f} MB); lost {} samples, "
      "dropped {}",
      r.messages_written, r.topics.size(), files, static_cast<double>(r.bytes_written) / 1e6,
      r.lost(), r.dropped());
}

// SIGUSR1 asks for a snapshot. Blocked in every thread (block_snapshot_signal() before any
// thread starts) and taken by one sigwait thread, started once StopSignal has blocked SIGINT and
// SIGTERM too (a thread that did not block them would die of them): no work in a handler.
std::atomic<int> snapshot_requests{0};

sigset_t snapshot_signal() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGUSR1);
  return set;
}

void block_snapshot_signal() {
  const sigset_t set = snapshot_signal();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

void start_snapshot_signal_thread() {
  std::thread([set = snapshot_signal()] {
    for (;;) {
      int sig = 0;
      if (sigwait(&set, &sig) == 0) ++snapshot_requests;
    }
  }).detach();
}

}  // namespace

int main(int argc, char** argv) {
  block_snapshot_signal();
  runtime::StopSignal::install();
  start_snapshot_signal_thread();
  // Past a file size limit (ulimit -f) write() should fail with EFBIG, handled like a full disk,
  // instead of the process being killed.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "Record DDS topics into an MCAP file: each type's IDL as an omgidl schema, each sample's "
      "CDR payload as a message (log time = reception, publish time = source stamp), chunks "
      "closed at least once a second. Topics are followed as they appear. --all (the default) "
      "leaves out the plain camera/*/frame topics (10 MB per sample; a raw reader would have "
      "each copied through the transport): record the compact camera/*/image, or name the "
      "frames with --topics / add --include-frames. Stop with Ctrl-C (SIGINT) or SIGTERM. Each "
      "file ends with Metadata records 'lost_samples' and 'dropped_samples' (per topic). With "
      "--snapshot S nothing is written continuously: the last S seconds stay in memory and go to "
      "<stem>_snapshot_<n>_<request|fault>.mcap on SIGUSR1 (`kill -USR1 <pid>`) and when a "
      "recorded robot/status (RobotStatus) reports a new stop reason or fault.",
      "vigor record"};
  recorder::RecordOptions options;
  std::string output;
  bool all = false;
  double split_mb = 0;
  double split_s = 0;
  double duration_s = 0;
  double queue_mb = 512;
  double snapshot_s = 0;
  double snapshot_mb = 512;
  bool no_fault_snapshot = false;
  std::string compression = "zstd";
  std::string log_level = "info";
  app.add_option("-o,--output", output,
                 "Output file (default: vigor_<date>_<time>.mcap); with "
                 "splitting, <stem>_<n>.mcap");
  auto* all_flag = app.add_flag("-a,--all", all, "Every topic (default) but camera/*/frame");
  app.add_option("-t,--topics", options.filter.topics, "Topics or glob patterns to record")
      ->excludes(all_flag);
  app.add_option("-x,--exclude", options.filter.exclude, "Topics or glob patterns to leave out");
  app.add_flag("--include-frames", options.filter.include_plain_frames,
               "With --all, also record the plain camera/*/frame topics");
  auto* split_size =
      app.add_option("--split-size", split_mb, "Start a new file after this many MB (0: never)")
          ->check(CLI::NonNegativeNumber);
  auto* split_duration = app.add_option("--split-duration", split_s,
                                        "Start a new file after this many seconds (0: never)")
                             ->check(CLI::NonNegativeNumber);
  auto* snapshot = app.add_option("--snapshot", snapshot_s,
                                  "Snapshot mode: keep the last S seconds in memory, write them "
                                  "on SIGUSR1 or a robot fault")
                       ->check(CLI::PositiveNumber)
                       ->excludes(split_size)
                       ->excludes(split_duration);
  app.add_option("--snapshot-mb", snapshot_mb,
                 "Snapshot mode: at most this many MB of samples in memory (the oldest go first)")
      ->check(CLI::Range(1.0, 1048576.0))
      ->capture_default_str()
      ->needs(snapshot);
  app.add_flag("--no-fault-snapshot", no_fault_snapshot,
               "Snapshot mode: do not write a snapshot when robot/status reports a fault")
      ->needs(snapshot);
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
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error")
      ->capture_default_str();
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
  if (snapshot_s > 0) {
    recorder::SnapshotOptions snap;
    snap.window = std::chrono::nanoseconds(static_cast<int64_t>(snapshot_s * 1e9));
    snap.max_bytes = static_cast<std::uint64_t>(snapshot_mb * 1e6);
    options.snapshot = snap;
    options.snapshot_on_fault = !no_fault_snapshot;
  }

  try {
    recorder::Recorder recorder(options);
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::nanoseconds(static_cast<int64_t>(duration_s * 1e9));
    // Polled by the recorder's main loop (at least every 200 ms).
    const auto stop_or_snapshot = [&] {
      for (int n = snapshot_requests.exchange(0); n > 0; --n) {
        recorder.request_snapshot("request", "requested by SIGUSR1");
      }
      return runtime::StopSignal::requested() ||
             (duration_s > 0 && std::chrono::steady_clock::now() >= until);
    };
    const auto report = recorder.run(stop_or_snapshot);
    log_report(report);
    if (!report.error.empty()) {
      spdlog::error("recording stopped: {} (the file is valid up to its last chunk)", report.error);
      return 1;
    }
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
