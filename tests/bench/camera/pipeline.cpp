#include "pipeline.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <vector>

#include "vigor/runtime/process.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"

namespace vigor::bench_camera {

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr const char* kAddress = "127.0.0.1";
constexpr const char* kCameraName = "bench_camera_gige";

bool gvcp_in_use() {
  std::ifstream in("/proc/net/udp");
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(" 0100007F:0F74 ") != std::string::npos) return true;
  }
  return false;
}

bool wait_for(const std::function<bool()>& condition, std::chrono::duration<double> timeout) {
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  while (Clock::now() < until) {
    if (condition()) return true;
    std::this_thread::sleep_for(10ms);
  }
  return condition();
}

// Nearest-rank percentile of durations in ns, as microseconds.
double percentile_us(std::vector<int64_t>& sorted_ns, double p) {
  if (sorted_ns.empty()) return NAN;
  const auto r = static_cast<size_t>(std::ceil(p * static_cast<double>(sorted_ns.size())));
  return static_cast<double>(sorted_ns[std::clamp<size_t>(r, 1, sorted_ns.size()) - 1]) / 1e3;
}

// A child whose output is kept (and shown with --verbose).
struct Child {
  Child(std::vector<std::string> argv, bool verbose, const std::string& tag)
      : lines(std::make_shared<Lines>()) {
    runtime::ProcessSpec spec;
    spec.argv = std::move(argv);
    spec.on_line = [l = lines, verbose, tag](const std::string& line) {
      if (verbose) std::fprintf(stderr, "[%s] %s\n", tag.c_str(), line.c_str());
      std::lock_guard lock(l->mutex);
      l->text.push_back(line);
    };
    process = std::make_unique<runtime::ChildProcess>(spec);
  }
  std::string tail(size_t n = 5) const {
    std::lock_guard lock(lines->mutex);
    std::string out;
    for (size_t i = lines->text.size() > n ? lines->text.size() - n : 0; i < lines->text.size(); ++i)
      out += lines->text[i] + "\n";
    return out;
  }
  std::vector<std::string> all() const {
    std::lock_guard lock(lines->mutex);
    return lines->text;
  }
  struct Lines {
    std::mutex mutex;
    std::vector<std::string> text;
  };
  std::shared_ptr<Lines> lines;
  std::unique_ptr<runtime::ChildProcess> process;
};

std::unique_ptr<Child> start_gige_sim(const RunSpec& spec) {
  if (!wait_gvcp_free(60)) throw std::runtime_error("UDP 127.0.0.1:3956 stays in use: another camera is serving");
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.3f", spec.rate_hz);
  auto sim = std::make_unique<Child>(
      std::vector<std::string>{spec.bin_dir + "/gige_sim", "-i", kAddress, "-s", "VIGORBENCH",
                               "--width", std::to_string(spec.width), "--height",
                               std::to_string(spec.height), "--frame-rate", rate},
      spec.verbose, "gige_sim");
  if (!wait_for([] { return gvcp_in_use(); }, 10s)) {
    throw std::runtime_error("gige_sim did not start serving: " + sim->tail());
  }
  return sim;
}

struct Window {
  std::mutex mutex;
  bool measuring = false;
  uint64_t last_seq = 0;
  uint64_t frames = 0, bytes = 0, lost = 0;
  int64_t first_ns = 0, last_ns = 0;
  std::vector<int64_t> latency_ns, to_write_ns, dds_ns;
};

}  // namespace

bool wait_gvcp_free(double timeout_s) {
  return wait_for([] { return !gvcp_in_use(); }, std::chrono::duration<double>(timeout_s));
}

RunResult run_dds(const RunSpec& spec, runtime::Participant& participant) {
  RunResult result;
  std::unique_ptr<Child> sim;
  try {
    sim = start_gige_sim(spec);
  } catch (const std::exception& e) {
    result.error = e.what();
    return result;
  }

  std::mutex health_mutex;
  std::optional<msg::Health> health;
  runtime::Subscriber<msg::Health> health_sub(
      participant, "health", runtime::QosKind::kLatched,
      [&](const msg::Health& h, const runtime::SampleMeta&) {
        if (h.name().to_string() != kCameraName) return;
        std::lock_guard lock(health_mutex);
        health = h;
      });
  const auto stat = [&](const std::string& key) -> double {
    std::lock_guard lock(health_mutex);
    if (!health) return NAN;
    for (const auto& kv : health->stats())
      if (kv.key().to_string() == key) return kv.value();
    return NAN;
  };

  Window w;
  std::atomic<uint64_t> seen{0};
  runtime::Subscriber<msg::ImageFrame> frames(
      participant, "camera/bench/frame", runtime::QosKind::kImageFrame,
      [&](const msg::ImageFrame& m, const runtime::SampleMeta& meta) {
        const int64_t now = runtime::now_ns();
        ++seen;
        std::lock_guard lock(w.mutex);
        if (w.measuring) {
          if (w.frames == 0) w.first_ns = now;
          w.last_ns = now;
          ++w.frames;
          w.bytes += m.data_size();
          w.latency_ns.push_back(now - m.stamp_ns());
          w.to_write_ns.push_back(meta.source_timestamp_ns - m.stamp_ns());
          w.dds_ns.push_back(now - meta.source_timestamp_ns);
          if (w.last_seq != 0 && m.seq() > w.last_seq + 1) w.lost += m.seq() - w.last_seq - 1;
        }
        w.last_seq = m.seq();
      });

  Child camera({spec.bin_dir + "/camera_gige", "--name", kCameraName, "--domain",
                std::to_string(participant.domain_id()), "--set", "device=127.0.0.1", "--set",
                "camera_id=bench", "--set", "gev.packet_size=" + std::to_string(spec.packet_size),
                "--set", "capture.buffer_count=16"},
               spec.verbose, "camera_gige");
  if (!wait_for([&] { return seen.load() > 0; }, 30s)) {
    result.error = "no frame on camera/bench/frame within 30 s: " + camera.tail();
    camera.process->stop();
    sim->process->stop();
    return result;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(spec.warmup_s));
  const double failed_before = stat("failed");
  {
    std::lock_guard lock(w.mutex);
    w.measuring = true;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(spec.measure_s));
  {
    std::lock_guard lock(w.mutex);
    w.measuring = false;
  }
  // The statistics of the window's end come with the next heartbeat (1 s).
  std::this_thread::sleep_for(1200ms);
  const double failed_after = stat("failed");
  result.dropped_no_loan = static_cast<uint64_t>(std::max(0.0, stat("dropped_no_loan")));
  result.copy_us = stat("copy_us");
  result.torn = frames.torn();
  camera.process->stop();
  sim->process->stop();

  std::lock_guard lock(w.mutex);
  result.ok = w.frames > 1;
  result.frames = w.frames;
  const double span_s = static_cast<double>(w.last_ns - w.first_ns) / 1e9;
  if (w.frames > 1 && span_s > 0) {
    result.fps = static_cast<double>(w.frames - 1) / span_s;
    result.MBps = result.fps * static_cast<double>(w.bytes) / static_cast<double>(w.frames) / 1e6;
  }
  // Failed over the whole run (warm-up included) when the window's own count is unknown.
  const double failed = std::isnan(failed_before) ? failed_after : failed_after - failed_before;
  result.failed_frames = std::isnan(failed) ? 0 : static_cast<uint64_t>(std::max(0.0, failed));
  result.lost_frames = w.lost;
  std::sort(w.latency_ns.begin(), w.latency_ns.end());
  result.latency_p50_us = percentile_us(w.latency_ns, 0.50);
  result.latency_p99_us = percentile_us(w.latency_ns, 0.99);
  result.latency_max_us = w.latency_ns.empty() ? NAN : static_cast<double>(w.latency_ns.back()) / 1e3;
  std::sort(w.to_write_ns.begin(), w.to_write_ns.end());
  result.to_write_p50_us = percentile_us(w.to_write_ns, 0.50);
  result.to_write_p99_us = percentile_us(w.to_write_ns, 0.99);
  std::sort(w.dds_ns.begin(), w.dds_ns.end());
  result.dds_p50_us = percentile_us(w.dds_ns, 0.50);
  result.dds_p99_us = percentile_us(w.dds_ns, 0.99);
  if (!result.ok) result.error = "fewer than 2 frames in the window";
  return result;
}

RunResult run_aravis(const RunSpec& spec) {
  RunResult result;
  std::unique_ptr<Child> sim;
  try {
    sim = start_gige_sim(spec);
  } catch (const std::exception& e) {
    result.error = e.what();
    return result;
  }
  const int n = std::max(10, static_cast<int>(spec.rate_hz * (spec.warmup_s + spec.measure_s)));
  Child probe({spec.bin_dir + "/vigor_camera_probe", "-d", kAddress, "-n", std::to_string(n),
               "--packet-size", std::to_string(spec.packet_size), "--set",
               "capture.buffer_count=16", "--json"},
              spec.verbose, "probe");
  const auto status = probe.process->wait_for(std::chrono::milliseconds(
      static_cast<int64_t>(1000 * (20 + 2 * (spec.warmup_s + spec.measure_s)))));
  sim->process->stop();
  if (!status) {
    probe.process->stop();
    result.error = "vigor_camera_probe did not finish: " + probe.tail();
    return result;
  }
  for (const auto& line : probe.all()) {
    if (line.empty() || line.front() != '{') continue;
    try {
      const auto j = nlohmann::json::parse(line);
      result.frames = j.at("frames").get<uint64_t>();
      result.fps = j.at("fps").get<double>();
      result.MBps = j.at("MBps").get<double>();
      result.failed_frames = j.at("failed_frames").get<uint64_t>();
      result.latency_p50_us = j.at("latency_p50_us").get<double>();
      result.latency_p99_us = j.at("latency_p99_us").get<double>();
      result.ok = status->success() && result.frames > 1;
    } catch (const std::exception& e) {
      result.error = std::string("cannot read the probe's JSON: ") + e.what();
    }
  }
  if (!result.ok && result.error.empty()) {
    result.error = "vigor_camera_probe " + status->describe() + ": " + probe.tail();
  }
  return result;
}

}  // namespace vigor::bench_camera
