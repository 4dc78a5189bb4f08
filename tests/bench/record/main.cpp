// vigor_bench_record (issue 6, item 5): the real `vigor record` process records what a publisher
// process sends (640x480 Mono8 images at 100 Hz plus velocity screws at 250 Hz, then 2448x2048
// at 20 Hz plus the screws) for --duration seconds. Per case one JSON line: lost_samples
// (published but not in the file; goal 0), MBps_written (file bytes per second of publishing),
// cpu_percent (the recorder's utime+stime over the publishing window and the drain after it,
// 100 = one core) and recorder_rss_mb (its VmHWM).
#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>
#include <vigor/mcap/reader.hpp>

#include "proc_stats.hpp"
#include "vigor/recorder/record_metadata.hpp"
#include "vigor/runtime/process.hpp"

using namespace vigor;
using nlohmann::ordered_json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string self_dir() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) throw std::runtime_error("cannot resolve /proc/self/exe");
  std::string p(path, static_cast<size_t>(n));
  return p.substr(0, p.find_last_of('/'));
}

double rounded(double v, int decimals = 1) {
  if (!std::isfinite(v)) return -1.0;
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one;
}

class Lines {
 public:
  explicit Lines(bool echo) : echo_(echo) {}
  std::function<void(const std::string&)> sink() {
    return [this](const std::string& line) {
      if (echo_) std::fprintf(stderr, "%s\n", line.c_str());
      std::lock_guard lock(mutex_);
      lines_.push_back(line);
    };
  }
  bool contains(const std::string& text) {
    std::lock_guard lock(mutex_);
    for (const auto& l : lines_) {
      if (l.find(text) != std::string::npos) return true;
    }
    return false;
  }
  std::string last_starting_with(char c) {
    std::lock_guard lock(mutex_);
    for (auto it = lines_.rbegin(); it != lines_.rend(); ++it) {
      if (!it->empty() && (*it)[0] == c) return *it;
    }
    return "";
  }
  std::string all() {
    std::lock_guard lock(mutex_);
    std::string s;
    for (const auto& l : lines_) s += l + "\n";
    return s;
  }

 private:
  bool echo_;
  std::mutex mutex_;
  std::vector<std::string> lines_;
};

bool wait_until(const std::function<bool()>& condition, std::chrono::seconds timeout) {
  const auto until = Clock::now() + timeout;
  while (Clock::now() < until) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return condition();
}

struct Case {
  int width, height;
  double rate_hz;
};

struct Settings {
  std::string bin_dir;
  fs::path dir;
  int domain = 92;
  double duration_s = 60;
  double screw_rate_hz = 250;
  std::string compression = "zstd";
  bool keep = false;
  bool verbose = false;
};

ordered_json run_case(const Case& c, const Settings& s) {
  const std::string name = std::to_string(c.width) + "x" + std::to_string(c.height) + "_mono8_" +
                           std::to_string(static_cast<int>(c.rate_hz)) + "hz";
  ordered_json out = {{"case", name},
                      {"width", c.width},
                      {"height", c.height},
                      {"rate_hz", c.rate_hz},
                      {"screw_rate_hz", s.screw_rate_hz},
                      {"duration_s", s.duration_s},
                      {"compression", s.compression}};
  const fs::path file = s.dir / ("bench_record_" + name + ".mcap");
  fs::remove(file);
  const std::string domain = std::to_string(s.domain);

  Lines recorder_out(s.verbose), publisher_out(s.verbose);
  runtime::ChildProcess recorder(
      runtime::ProcessSpec{{s.bin_dir + "/vigor_record", "--domain", domain, "-o", file.string(),
                            "--compression", s.compression, "--topics", "bench/*"},
                           {},
                           recorder_out.sink(),
                           {}});
  runtime::ChildProcess publisher(runtime::ProcessSpec{
      {s.bin_dir + "/vigor_bench_record_publisher", "--domain", domain, "--width",
       std::to_string(c.width), "--height", std::to_string(c.height), "--rate",
       std::to_string(c.rate_hz), "--screw-rate", std::to_string(s.screw_rate_hz), "--duration",
       std::to_string(s.duration_s)},
      {},
      publisher_out.sink(),
      {}});
  const auto fail = [&](const std::string& why) {
    out["error"] = why;
    recorder.stop();
    publisher.stop();
    if (!s.verbose)
      std::fprintf(stderr, "%s\n%s", recorder_out.all().c_str(), publisher_out.all().c_str());
    return out;
  };
  if (!wait_until([&] { return publisher_out.contains("publishing"); }, std::chrono::seconds(60))) {
    return fail("the publisher never started (no reader?)");
  }
  const auto cpu_start = bench_record::cpu_seconds(recorder.pid());
  const auto wall_start = Clock::now();
  const auto publisher_status =
      publisher.wait_for(std::chrono::milliseconds(static_cast<int64_t>(s.duration_s * 1e3)) +
                         std::chrono::seconds(60));
  const auto publish_end = Clock::now();
  if (!publisher_status || !publisher_status->success()) return fail("the publisher failed");
  // The recorder drains its queue and closes its last chunk (at most 0.9 s old) meanwhile.
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const auto cpu_end = bench_record::cpu_seconds(recorder.pid());
  const auto wall_end = Clock::now();
  const auto rss = bench_record::peak_rss_mb(recorder.pid());
  recorder.send_signal(SIGINT);
  const auto recorder_status = recorder.wait_for(std::chrono::seconds(120));
  if (!recorder_status || !recorder_status->success()) return fail("vigor_record failed");

  const auto published = ordered_json::parse(publisher_out.last_starting_with('{'));
  const std::uint64_t images_published = published["images"];
  const std::uint64_t screws_published = published["screws"];
  mcap::McapReader reader(file);
  const mcap::FileInfo info = reader.info();
  std::uint64_t images_recorded = 0, screws_recorded = 0;
  for (const auto& ch : info.channels) {
    if (ch.topic == "bench/camera/image") images_recorded = ch.message_count;
    if (ch.topic == "bench/cmd_screw") screws_recorded = ch.message_count;
  }
  const auto missing = [](std::uint64_t sent, std::uint64_t got) {
    return sent > got ? sent - got : 0;
  };
  const auto reported_lost =
      recorder::counts_from_metadata(info.metadata, recorder::kLostSamplesMetadata);
  const auto reported_dropped =
      recorder::counts_from_metadata(info.metadata, recorder::kDroppedSamplesMetadata);
  std::uint64_t recorder_lost = 0, recorder_dropped = 0;
  if (reported_lost) {
    for (const auto& [t, n] : *reported_lost) recorder_lost += n;
  }
  if (reported_dropped) {
    for (const auto& [t, n] : *reported_dropped) recorder_dropped += n;
  }
  const double publish_s = published["seconds"];
  const double window_s = std::chrono::duration<double>(wall_end - wall_start).count();
  const double cpu_s = cpu_start && cpu_end ? *cpu_end - *cpu_start : NAN;
  const double payload_mb =
      static_cast<double>(images_recorded) * static_cast<double>(published["image_bytes"]) / 1e6;
  out["lost_samples"] =
      missing(images_published, images_recorded) + missing(screws_published, screws_recorded);
  out["MBps_written"] = rounded(static_cast<double>(info.file_size) / 1e6 / publish_s, 2);
  out["cpu_percent"] = rounded(100.0 * cpu_s / window_s);
  out["recorder_rss_mb"] = rounded(rss.value_or(NAN));
  out["images_published"] = images_published;
  out["images_recorded"] = images_recorded;
  out["screws_published"] = screws_published;
  out["screws_recorded"] = screws_recorded;
  out["recorder_reported_lost"] = recorder_lost;
  out["recorder_reported_dropped"] = recorder_dropped;
  out["images_skipped_late_by_publisher"] = published["images_skipped_late"];
  out["payload_MBps"] = rounded(payload_mb / publish_s, 2);
  out["file_MB"] = rounded(static_cast<double>(info.file_size) / 1e6);
  out["publish_s"] = rounded(publish_s, 2);
  out["cpu_window_s"] = rounded(window_s, 2);
  out["publish_to_stop_s"] =
      rounded(std::chrono::duration<double>(publish_end - wall_start).count(), 2);
  out["loadavg_1min"] = load_average();
  if (!s.keep) fs::remove(file);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vigor_bench_record: the vigor_record process recording 640x480 Mono8 at 100 Hz "
      "plus screws at 250 Hz, then 2448x2048 at 20 Hz plus screws, from a publisher "
      "process. One JSON line per case."};
  Settings s;
  bool json = false;
  std::string dir = fs::temp_directory_path().string();
  app.add_flag("--json", json,
               "JSON lines on stdout (the default output; kept for symmetry with "
               "the other benchmarks)");
  app.add_option("--duration", s.duration_s, "seconds of publishing per case")
      ->check(CLI::Range(1.0, 3600.0))
      ->capture_default_str();
  app.add_option("--domain", s.domain, "DDS domain of the run")->check(CLI::Range(0, 232));
  app.add_option("--dir", dir, "where the recordings go (deleted unless --keep)");
  app.add_option("--compression", s.compression, "vigor record --compression")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}))
      ->capture_default_str();
  app.add_flag("--keep", s.keep, "keep the recordings");
  app.add_flag("-v,--verbose", s.verbose, "show the output of both processes");
  CLI11_PARSE(app, argc, argv);
  (void)json;
  s.bin_dir = self_dir();
  s.dir = dir;

  const std::vector<Case> cases = {{640, 480, 100}, {2448, 2048, 20}};
  int exit_code = 0;
  for (const Case& c : cases) {
    const ordered_json line = run_case(c, s);
    if (line.contains("error")) exit_code = 1;
    std::printf("%s\n", line.dump().c_str());
    std::fflush(stdout);
  }
  return exit_code;
}
