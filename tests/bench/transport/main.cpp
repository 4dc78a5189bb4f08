// vigor_bench_transport: round trip (frame out, small ack back) between two processes on one
// host for the screw and image topics, with a memcpy of each image size as the reference
// (issue 2, item 7). JSON lines on stdout with --json, a table on stderr.
#include <CLI/CLI.hpp>
#include <limits.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cases.hpp"
#include "memcpy_reference.hpp"
#include "peer.hpp"
#include "sender.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/participant.hpp"

using namespace vigor::bench;
using nlohmann::ordered_json;

namespace {

constexpr int kMemcpyIterations = 1000;

std::string self_executable() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) throw std::runtime_error("cannot resolve /proc/self/exe");
  return std::string(path, static_cast<size_t>(n));
}

// Rounded for readable lines; JSON has no NaN, so a case without a single ack reports -1.
double json_number(double v, int decimals = 1) {
  if (std::isnan(v)) return -1.0;
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

struct Row {
  std::string name, type, transport;
  size_t bytes = 0;
  double p50 = 0, p99 = 0, max = 0, rate = 0;
  uint64_t lost = 0;
  std::string extra;
};

void print_table(const std::vector<Row>& rows) {
  std::fprintf(stderr, "\n%-28s %-13s %-17s %9s %9s %9s %9s %8s %5s  %s\n", "case", "type",
               "transport", "bytes", "p50_us", "p99_us", "max_us", "rate_hz", "lost", "notes");
  for (const Row& r : rows) {
    std::fprintf(stderr, "%-28s %-13s %-17s %9zu %9.1f %9.1f %9.1f %8.1f %5llu  %s\n",
                 r.name.c_str(), r.type.c_str(), r.transport.c_str(), r.bytes, r.p50, r.p99, r.max,
                 r.rate, static_cast<unsigned long long>(r.lost), r.extra.c_str());
  }
}

void emit(bool json, const ordered_json& line) {
  if (json) std::cout << line.dump() << std::endl;
}

Row run_transport_case(const CaseSpec& spec, const SenderOptions& options,
                       const std::string& profile, bool json) {
  spdlog::info("case {} ({} at {} Hz, {} s)", spec.name, spec.type_name(), spec.rate_hz,
               options.seconds);
  const CaseResult r = run_case(spec, options);
  ordered_json line{{"case", spec.name},
                    {"type", spec.type_name()},
                    {"transport", spec.transport},
                    {"bytes", r.bytes},
                    {"sample_bytes", r.sample_bytes},
                    {"p50_us", json_number(r.round_trip.p50_us)},
                    {"p99_us", json_number(r.round_trip.p99_us)},
                    {"max_us", json_number(r.round_trip.max_us)},
                    {"one_way_p50_us", json_number(r.delivery.p50_us)},
                    {"one_way_p99_us", json_number(r.delivery.p99_us)},
                    {"rate_hz", json_number(r.rate_hz, 2)},
                    {"nominal_hz", spec.rate_hz},
                    {"sent", r.sent},
                    {"lost", r.lost},
                    {"bad_pixels", r.bad_pixels},
                    {"send_failed", r.send_failed},
                    {"write_p50_us", json_number(r.write_call.p50_us)},
                    {"write_p99_us", json_number(r.write_call.p99_us)},
                    {"seconds", options.seconds},
                    {"profile", profile}};
  if (spec.payload == Payload::kImageFrame) {
    line["loan_p50_us"] = json_number(r.loan_call.p50_us);
    line["loan_p99_us"] = json_number(r.loan_call.p99_us);
  }
  emit(json, line);
  char extra[128];
  std::snprintf(extra, sizeof extra, "one way p50 %.1f us, p99 %.1f; write p50 %.1f us%s",
                r.delivery.p50_us, r.delivery.p99_us, r.write_call.p50_us,
                r.bad_pixels ? ", BAD PIXELS" : "");
  return Row{spec.name, spec.type_name(), spec.transport, r.bytes, r.round_trip.p50_us,
             r.round_trip.p99_us, r.round_trip.max_us, r.rate_hz, r.lost, extra};
}

Row run_memcpy_case(const std::string& name, size_t bytes, bool json) {
  spdlog::info("case {} ({} bytes, {} copies)", name, bytes, kMemcpyIterations);
  const LatencyStats s = memcpy_reference(bytes, kMemcpyIterations);
  const double copies_per_s = 1e6 / s.p50_us;  // at the median copy time
  emit(json, ordered_json{{"case", name},
                          {"type", "bytes"},
                          {"transport", "memcpy"},
                          {"bytes", bytes},
                          {"p50_us", json_number(s.p50_us)},
                          {"p99_us", json_number(s.p99_us)},
                          {"max_us", json_number(s.max_us)},
                          {"rate_hz", json_number(copies_per_s, 2)},
                          {"lost", 0},
                          {"copies", s.count},
                          {"cache_bytes", last_level_cache_bytes()}});
  return Row{name, "bytes", "memcpy", bytes, s.p50_us, s.p99_us, s.max_us, copies_per_s, 0,
             "uncached src+dst; rate = 1/p50"};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Round trip (frame + small ack) between two processes on one host, per topic type, and "
      "one memcpy of each image size as the reference (issue 2, item 7)."};
  bool json = false;
  SenderOptions options;
  std::vector<std::string> only;
  std::string peer_case;
  std::string log_level = "info";
  app.add_flag("--json", json, "one JSON object per result line on stdout");
  app.add_option("--seconds", options.seconds, "measured seconds per case (after 1 s warm-up)")
      ->check(CLI::Range(0.5, 3600.0))
      ->capture_default_str();
  app.add_option("--domain", options.domain_id,
                 "DDS domain id (default: $VIGOR_DOMAIN_ID, else 0)");
  app.add_option("--dds-profiles", options.profiles_file,
                 "Fast DDS XML profiles (default: $VIGOR_DDS_PROFILES, else deploy/dds/one-host.xml)");
  app.add_option("--case", only, "run only these cases (repeatable): velocity_screw, "
                                 "image_frame_640x480_mono8, ..., memcpy_640x480_mono8, ...");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();
  // The echo side, started by this program itself.
  app.add_option("--peer", peer_case)->group("");
  CLI11_PARSE(app, argc, argv);

  try {
    vigor::runtime::setup_logging("vigor_bench_transport", log_level);
    if (!peer_case.empty()) {
      return run_peer(find_case(peer_case), options.domain_id, options.profiles_file);
    }
    options.self_exe = self_executable();
    const std::string profile = vigor::runtime::resolve_profiles_file(options.profiles_file);
    // The plan: each image size's two transports, then the memcpy of that size, in one run.
    struct Step {
      std::string name;
      const CaseSpec* spec = nullptr;  // nullptr: the memcpy of `bytes`
      size_t bytes = 0;
    };
    const auto cases = all_cases();
    std::vector<Step> plan;
    for (size_t i = 0; i < cases.size(); ++i) {
      plan.push_back({cases[i].name, &cases[i], 0});
      const bool last_of_size =
          cases[i].width > 0 && (i + 1 == cases.size() || cases[i + 1].width != cases[i].width ||
                                 cases[i + 1].height != cases[i].height);
      if (last_of_size) {
        plan.push_back({"memcpy_" + std::to_string(cases[i].width) + "x" +
                            std::to_string(cases[i].height) + "_mono8",
                        nullptr, cases[i].image_bytes()});
      }
    }
    const std::set<std::string> selected(only.begin(), only.end());
    for (const auto& name : selected) {
      if (std::none_of(plan.begin(), plan.end(), [&](const Step& s) { return s.name == name; })) {
        std::string known;
        for (const Step& s : plan) known += " " + s.name;
        throw std::invalid_argument("--case: unknown case '" + name + "', expected one of:" + known);
      }
    }
    std::vector<Row> rows;
    for (const Step& step : plan) {
      if (!selected.empty() && !selected.count(step.name)) continue;
      rows.push_back(step.spec ? run_transport_case(*step.spec, options, profile, json)
                               : run_memcpy_case(step.name, step.bytes, json));
    }
    print_table(rows);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
