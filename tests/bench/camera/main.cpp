// vigor_bench_camera: gige_sim -> camera_gige -> DDS subscriber, each its own process, for
// 640x480 and 2048x2048 Mono8 at the highest sustained rate (issue 5, item 4), beside the same
// stream measured at the Aravis callback alone (vigor_camera_probe), so that what camera_gige and
// DDS add is visible. One JSON object per case on stdout with --json; a table on stderr.
#include <limits.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "pipeline.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/participant.hpp"

using namespace vigor::bench_camera;
using nlohmann::ordered_json;

namespace {

std::string self_dir() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) throw std::runtime_error("cannot resolve /proc/self/exe");
  std::string p(path, static_cast<size_t>(n));
  return p.substr(0, p.find_last_of('/'));
}

double rounded(double v, int decimals = 1) {
  if (!std::isfinite(v)) return -1.0;  // JSON has no NaN
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

std::string load_average() {
  std::ifstream in("/proc/loadavg");
  std::string one;
  in >> one;
  return one;
}

struct Case {
  int width, height;
  std::vector<double> rates;  // tried in order; the last one sustained is reported
};

// Sustained: the reader got (nearly) every frame the camera was asked for, none failed.
bool sustained(const RunResult& r, double rate_hz) {
  return r.ok && r.fps >= 0.95 * rate_hz && r.failed_frames == 0 &&
         r.lost_frames <= r.frames / 100;
}

std::vector<double> parse_rates(const std::string& text) {
  std::vector<double> rates;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) rates.push_back(std::stod(item));
  return rates;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vigor_bench_camera: gige_sim -> camera_gige -> DDS reader on loopback, 640x480 "
               "and 2048x2048 Mono8 at the highest sustained rate, against the Aravis callback "
               "alone"};
  bool json = false, verbose = false;
  int domain = 91;
  double measure_s = 3.0, warmup_s = 1.0;
  std::string rates_small = "100,150,200,250,300,400", rates_large = "20,30,40,50,60,80";
  app.add_flag("--json", json, "one JSON object per case on stdout");
  app.add_flag("-v,--verbose", verbose, "show the output of every process");
  app.add_option("--domain", domain, "DDS domain of the run")->check(CLI::Range(0, 232));
  app.add_option("--measure", measure_s, "seconds measured per rate")->check(CLI::Range(0.5, 60.0));
  app.add_option("--warmup", warmup_s, "seconds skipped after the first frame")
      ->check(CLI::Range(0.0, 60.0));
  app.add_option("--rates-640x480", rates_small, "frame rates tried for 640x480, ascending");
  app.add_option("--rates-2048x2048", rates_large, "frame rates tried for 2048x2048, ascending");
  CLI11_PARSE(app, argc, argv);
  vigor::runtime::setup_logging("vigor_bench_camera", verbose ? "info" : "warn");

  const std::vector<Case> cases = {{640, 480, parse_rates(rates_small)},
                                   {2048, 2048, parse_rates(rates_large)}};
  RunSpec base;
  base.bin_dir = self_dir();
  base.verbose = verbose;
  base.measure_s = measure_s;
  base.warmup_s = warmup_s;
  vigor::runtime::Participant participant(
      vigor::runtime::ParticipantOptions{"bench_camera", domain, "", "vigor_participant"});

  std::fprintf(stderr, "%-10s %7s %8s %8s %6s %5s %10s %10s | %8s %10s %10s | %9s %9s\n",
               "case", "rate", "fps", "MBps", "failed", "lost", "p50_us", "p99_us", "arv_fps",
               "arv_p50_us", "arv_p99_us", "added_p50", "added_p99");
  int exit_code = 0;
  for (const Case& c : cases) {
    RunSpec spec = base;
    spec.width = c.width;
    spec.height = c.height;
    ordered_json tried = ordered_json::array();
    std::optional<std::pair<double, RunResult>> best;
    RunResult last;
    for (double rate : c.rates) {
      spec.rate_hz = rate;
      last = run_dds(spec, participant);
      tried.push_back({{"rate_hz", rate},
                       {"fps", rounded(last.fps)},
                       {"failed_frames", last.failed_frames},
                       {"lost_frames", last.lost_frames},
                       {"latency_p99_us", rounded(last.latency_p99_us)},
                       {"error", last.error}});
      if (!sustained(last, rate)) break;
      best = {rate, last};
    }
    const bool ok = best.has_value();
    const double rate = ok ? best->first : c.rates.front();
    const RunResult dds = ok ? best->second : last;
    spec.rate_hz = rate;
    const RunResult aravis = run_aravis(spec);
    if (!ok || !aravis.ok) exit_code = 1;

    const std::string name = std::to_string(c.width) + "x" + std::to_string(c.height) + "_mono8";
    ordered_json line = {{"case", name},
                         {"width", c.width},
                         {"height", c.height},
                         {"encoding", "mono8"},
                         {"packet_size", spec.packet_size},
                         {"rate_hz", rate},
                         {"sustained", ok},
                         {"frames", dds.frames},
                         {"fps", rounded(dds.fps)},
                         {"MBps", rounded(dds.MBps)},
                         {"failed_frames", dds.failed_frames},
                         {"lost_frames", dds.lost_frames},
                         {"dropped_no_loan", dds.dropped_no_loan},
                         {"torn", dds.torn},
                         {"latency_p50_us", rounded(dds.latency_p50_us)},
                         {"latency_p99_us", rounded(dds.latency_p99_us)},
                         {"latency_max_us", rounded(dds.latency_max_us)},
                         {"to_write_p50_us", rounded(dds.to_write_p50_us)},
                         {"to_write_p99_us", rounded(dds.to_write_p99_us)},
                         {"dds_p50_us", rounded(dds.dds_p50_us)},
                         {"dds_p99_us", rounded(dds.dds_p99_us)},
                         {"copy_us", rounded(dds.copy_us)},
                         {"aravis_fps", rounded(aravis.fps)},
                         {"aravis_MBps", rounded(aravis.MBps)},
                         {"aravis_failed_frames", aravis.failed_frames},
                         {"aravis_latency_p50_us", rounded(aravis.latency_p50_us)},
                         {"aravis_latency_p99_us", rounded(aravis.latency_p99_us)},
                         // What camera_gige and DDS add, per frame of the same run: the copy
                         // into the loan and write -> delivery (separate runs of the probe and
                         // the pipeline differ by the machine's load more than by this).
                         {"added_p50_us", rounded(dds.copy_us + dds.dds_p50_us)},
                         {"added_p99_us", rounded(dds.copy_us + dds.dds_p99_us)},
                         {"load_average", load_average()},
                         {"tried", tried}};
    if (!dds.error.empty()) line["error"] = dds.error;
    if (!aravis.error.empty()) line["aravis_error"] = aravis.error;
    if (json) std::cout << line.dump() << std::endl;
    std::fprintf(stderr,
                 "%-10s %7.0f %8.1f %8.1f %6llu %5llu %10.0f %10.0f | %8.1f %10.0f %10.0f | %9.0f "
                 "%9.0f\n",
                 (std::to_string(c.width) + "x" + std::to_string(c.height)).c_str(), rate, dds.fps,
                 dds.MBps, static_cast<unsigned long long>(dds.failed_frames),
                 static_cast<unsigned long long>(dds.lost_frames), dds.latency_p50_us,
                 dds.latency_p99_us, aravis.fps, aravis.latency_p50_us, aravis.latency_p99_us,
                 dds.copy_us + dds.dds_p50_us, dds.copy_us + dds.dds_p99_us);
  }
  return exit_code;
}
