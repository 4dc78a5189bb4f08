// vigor_bench_two_host (issue 16): one-way latency and loss of a screw and of a compact image
// from the vision host to the control host, over the two-host network of tests/two_host (three
// network namespaces on this machine, the hosts joined through a router) with the deployment's
// two-host profiles, deploy/dds/vision-pc.xml and control-pc.xml. One JSON object per case on
// stdout with --json, a table and the log on stderr.
//
// Latency is one way, from the sender's write call to the start of the receiver's handler (the
// sample deserialized), on the one CLOCK_MONOTONIC that the namespaces share (endpoints.cpp).
// `lost` counts the measured sequence numbers that never reached the handler.
//
// This program is also both ends of every case: it starts itself with --role receive on the
// control host and --role send on the vision host, fresh for each case, so that no case inherits
// another's queues or matches.
#include <limits.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cases.hpp"
#include "endpoints.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/test/run_command.hpp"
#include "vigor/test/two_host_network.hpp"

using namespace std::chrono_literals;
using namespace vigor::bench::two_host;
using nlohmann::json;
using nlohmann::ordered_json;
using vigor::runtime::ChildProcess;
using vigor::runtime::StopSignal;
using vigor::test::CounterValue;
using vigor::test::TwoHostNetwork;

namespace {

// The profiles name 10.10.1.2 (vision) and 10.10.2.2 (control): the network must carry them.
constexpr int kSubnet = 10;
// Per pid, so that two runs never share a network; a run killed outright leaves names that the
// next run removes (remove_stale_networks).
constexpr const char* kPrefix = "vigor-bth-";
// After the last measured write: a 307 kB image takes a few ms to cross, a reliable screw's
// repair a heartbeat period; a sample later than this counts as lost.
constexpr auto kDrain = 1s;

struct Options {
  bool json = false;
  std::vector<std::string> cases;
  double seconds = 10;
  double warmup_seconds = 1;
  int domain_id = -1;
  std::string vision_profile = VIGOR_DDS_DIR "/vision-pc.xml";
  std::string control_profile = VIGOR_DDS_DIR "/control-pc.xml";
  std::string log_level = "info";
  std::string self_exe;
};

std::string self_executable() {
  char path[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) throw std::runtime_error("cannot resolve /proc/self/exe");
  return std::string(path, static_cast<size_t>(n));
}

// Namespaces of earlier runs whose process is gone (killed by SIGKILL, which no destructor
// survives). Their holders died with them, so only the names are left to delete.
void remove_stale_networks() {
  const std::regex name("^(vigor-bth-([0-9]+))-(vision|router|control)$");
  std::stringstream lines(vigor::test::run_command({"ip", "netns", "list"}).output);
  for (std::string line; std::getline(lines, line);) {
    const std::string ns = line.substr(0, line.find(' '));
    std::smatch m;
    if (!std::regex_match(ns, m, name)) continue;
    const auto pid = static_cast<pid_t>(std::stol(m[2].str()));
    if (pid == getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) continue;
    spdlog::info("removing namespace {} of an earlier run (pid {} is gone)", ns, pid);
    vigor::test::run_command({"ip", "netns", "del", ns});
  }
}

// The JSON lines of one end (its stdout), as they arrive on the child's reader thread; any other
// line goes to our stderr under the end's name.
class Inbox {
 public:
  explicit Inbox(std::string who) : who_(std::move(who)) {}

  std::function<void(const std::string&)> sink() {
    return [this](const std::string& line) {
      if (!line.empty() && line.front() == '{') {
        try {
          auto j = json::parse(line);
          std::lock_guard lock(mutex_);
          events_.push_back(std::move(j));
          return;
        } catch (const json::exception&) {
        }
      }
      std::fprintf(stderr, "[%s] %s\n", who_.c_str(), line.c_str());
    };
  }

  std::optional<json> find(const std::string& event) {
    std::lock_guard lock(mutex_);
    for (const auto& e : events_) {
      if (e.value("event", "") == event) return e;
    }
    return std::nullopt;
  }

  json wait(const std::string& event, ChildProcess& child, std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      if (auto e = find(event)) return *e;
      if (auto status = child.poll()) {
        throw std::runtime_error(who_ + " ended (" + status->describe() + ") before '" + event +
                                 "'");
      }
      if (StopSignal::requested()) throw std::runtime_error("interrupted");
      if (std::chrono::steady_clock::now() > until) {
        throw std::runtime_error(
            who_ + ": no '" + event + "' within " +
            std::to_string(std::chrono::duration_cast<std::chrono::seconds>(timeout).count()) +
            " s");
      }
      std::this_thread::sleep_for(20ms);
    }
  }

 private:
  std::string who_;
  std::mutex mutex_;
  std::vector<json> events_;
};

uint64_t delta(const std::map<std::string, CounterValue>& after,
               const std::map<std::string, CounterValue>& before, const std::string& name) {
  const auto a = after.find(name), b = before.find(name);
  if (a == after.end()) throw std::runtime_error("no nftables counter '" + name + "'");
  return a->second.packets - (b == before.end() ? 0 : b->second.packets);
}

double round_to(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

std::vector<std::string> endpoint_argv(const std::string& role, const CaseSpec& spec,
                                       const Options& o, const std::string& profile) {
  return {o.self_exe,
          "--role",
          role,
          "--case",
          spec.name,
          "--seconds",
          std::to_string(o.seconds),
          "--warmup-seconds",
          std::to_string(o.warmup_seconds),
          "--domain",
          std::to_string(vigor::runtime::resolve_domain_id(o.domain_id)),
          "--dds-profiles",
          profile,
          "--log-level",
          o.log_level};
}

std::unique_ptr<ChildProcess> start(std::vector<std::string> argv, Inbox& inbox) {
  vigor::runtime::ProcessSpec spec;
  spec.argv = std::move(argv);
  spec.on_line = inbox.sink();
  spec.capture_stderr = false;  // its log straight to ours, its stdout (JSON) to the inbox
  spec.stop_with_parent = true;
  return std::make_unique<ChildProcess>(spec);
}

ordered_json run_case(TwoHostNetwork& net, const CaseSpec& spec, const Options& o) {
  spdlog::info(
      "case {}: {} at {} Hz for {} s{}", spec.name, spec.type_name(), spec.rate_hz, o.seconds,
      spec.loss_one_in ? ", router dropping 1 packet in " + std::to_string(spec.loss_one_in) : "");
  Inbox rx_out("receiver " + spec.name), tx_out("sender " + spec.name);
  auto receiver =
      start(net.on_control(endpoint_argv("receive", spec, o, o.control_profile)), rx_out);
  auto sender = start(net.on_vision(endpoint_argv("send", spec, o, o.vision_profile)), tx_out);
  // Matched both ways before the go: a best-effort reader drops what comes from a writer it has
  // not matched yet, and the loss must not fall on discovery, which is not what is measured.
  rx_out.wait("matched", *receiver, 60s);
  tx_out.wait("matched", *sender, 60s);

  const auto vision_before = net.counters();
  const auto router_before = net.router_counters();
  if (spec.loss_one_in > 0) net.set_loss_one_in(spec.loss_one_in);
  sender->send_signal(SIGUSR1);
  const auto send_time = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::duration<double>(o.seconds + o.warmup_seconds));
  const json sent = tx_out.wait("sent", *sender, send_time + 60s);
  std::this_thread::sleep_for(kDrain);
  const auto vision_after = net.counters();
  const auto router_after = net.router_counters();
  if (spec.loss_one_in > 0) net.set_loss_one_in(0);

  const auto rx_status = receiver->stop(5s);
  receiver.reset();  // joins its reader: every line is in
  const auto result = rx_out.find("result");
  if (!result)
    throw std::runtime_error("receiver " + spec.name + " ended (" + rx_status.describe() +
                             ") without a result");
  const auto tx_status = sender->stop(5s);
  sender.reset();
  if (!tx_status.success()) spdlog::warn("sender {} ended {}", spec.name, tx_status.describe());

  const uint64_t n_sent = sent.at("sent");
  const uint64_t received = result->at("received");
  const uint64_t written = sent.at("written");
  const double window_s = sent.at("window_s");
  // Datagrams to the control host's user-data ports per sample written (warm-up included): the
  // RTPS fragments of a sample (the profiles cap a message at 1400 bytes), plus, on the reliable
  // topic, heartbeats.
  const double datagrams_per_sample =
      written ? static_cast<double>(delta(vision_after, vision_before, "data_to_control")) /
                    static_cast<double>(written)
              : 0.0;
  ordered_json line{{"case", spec.name},
                    {"p50_us", result->at("p50_us")},
                    {"p99_us", result->at("p99_us")},
                    {"max_us", result->at("max_us")},
                    {"min_us", result->at("min_us")},
                    {"sent", n_sent},
                    {"received", received},
                    {"lost", n_sent - std::min(n_sent, received)},
                    {"rate_hz", window_s > 0 ? round_to(received / window_s, 2) : 0.0},
                    {"nominal_hz", spec.rate_hz},
                    {"seconds", o.seconds},
                    {"type", spec.type_name()},
                    {"qos", spec.qos_name()},
                    {"payload_bytes", sent.at("payload_bytes")},
                    {"sample_bytes", sent.at("sample_bytes")},
                    {"datagrams_per_sample", round_to(datagrams_per_sample, 2)},
                    {"ip_fragments", delta(vision_after, vision_before, "fragments_to_control")},
                    {"duplicates", result->at("duplicates")},
                    {"bad_payload", result->at("bad_payload")},
                    {"write_failed", sent.at("write_failed")},
                    {"send_overruns", sent.at("overruns")},
                    {"loss_one_in", spec.loss_one_in}};
  if (spec.loss_one_in > 0) {
    // Forwarded both ways, from the go to the end of the drain, warm-up included.
    const uint64_t forwarded = delta(router_after, router_before, "forwarded_from_vision") +
                               delta(router_after, router_before, "forwarded_from_control");
    const uint64_t dropped = delta(router_after, router_before, "loss_dropped");
    const double p = forwarded ? static_cast<double>(dropped) / static_cast<double>(forwarded) : 0;
    line["router_forwarded"] = forwarded;
    line["router_dropped"] = dropped;
    line["router_drop_fraction"] = round_to(p, 4);
    // A best-effort sample arrives only if every one of its datagrams does.
    line["expected_received_fraction"] = std::pow(1.0 - p, datagrams_per_sample);
  }
  return line;
}

void print_table(const std::vector<ordered_json>& rows) {
  const auto num = [](const ordered_json& v) { return v.is_number() ? v.get<double>() : NAN; };
  std::fprintf(stderr, "\n%-22s %9s %9s %9s %7s %7s %7s %8s %10s\n", "case", "p50_us", "p99_us",
               "max_us", "sent", "recvd", "lost", "rate_hz", "dgram/smp");
  for (const auto& r : rows) {
    std::fprintf(stderr, "%-22s %9.1f %9.1f %9.1f %7llu %7llu %7llu %8.2f %10.2f\n",
                 r.at("case").get<std::string>().c_str(), num(r.at("p50_us")), num(r.at("p99_us")),
                 num(r.at("max_us")), static_cast<unsigned long long>(r.at("sent").get<uint64_t>()),
                 static_cast<unsigned long long>(r.at("received").get<uint64_t>()),
                 static_cast<unsigned long long>(r.at("lost").get<uint64_t>()),
                 num(r.at("rate_hz")), num(r.at("datagrams_per_sample")));
  }
}

int orchestrate(Options o) {
  if (const auto why = TwoHostNetwork::unavailable(); !why.empty()) {
    spdlog::error("the two-host network cannot be built here: {}", why);
    return 1;
  }
  o.self_exe = self_executable();
  remove_stale_networks();
  std::vector<ordered_json> rows;
  {
    TwoHostNetwork net({kPrefix + std::to_string(getpid()), kSubnet, ""});
    spdlog::info("vision host {} ({}), control host {} ({})", net.vision_address(),
                 o.vision_profile, net.control_address(), o.control_profile);
    for (const auto& name : o.cases) {
      rows.push_back(run_case(net, *find_case(name), o));
      if (o.json) std::cout << rows.back().dump() << std::endl;
    }
  }
  print_table(rows);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // First, before any thread exists: the sender's go (SIGUSR1) is waited for with sigtimedwait,
  // and every thread must block it, or one without the block would die of it.
  sigset_t usr1;
  sigemptyset(&usr1);
  sigaddset(&usr1, SIGUSR1);
  pthread_sigmask(SIG_BLOCK, &usr1, nullptr);

  CLI::App app{
      "One-way latency and loss from the vision host to the control host over a two-host "
      "network of namespaces on this machine (issue 16). Needs root."};
  Options o;
  for (const auto& c : all_cases()) o.cases.push_back(c.name);
  std::string role, one_case;
  app.add_flag("--json", o.json, "one JSON object per case on stdout");
  app.add_option("--cases", o.cases, "comma-separated, run in this order: " + case_names())
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--seconds", o.seconds, "measured seconds per case")
      ->check(CLI::Range(1.0, 600.0))
      ->capture_default_str();
  app.add_option("--warmup-seconds", o.warmup_seconds,
                 "sent before the measured part of each case, not counted")
      ->check(CLI::Range(0.0, 60.0))
      ->capture_default_str();
  app.add_option("--domain", o.domain_id, "DDS domain id (default: $VIGOR_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--vision-profile", o.vision_profile,
                 "Fast DDS profiles of the vision host (must name 10.10.1.2)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--control-profile", o.control_profile,
                 "Fast DDS profiles of the control host (must name 10.10.2.2)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, critical, off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  // The two ends, started by the orchestrator on their hosts.
  std::string profiles;
  app.add_option("--role", role)->group("")->check(CLI::IsMember({"send", "receive"}));
  app.add_option("--case", one_case)->group("");
  app.add_option("--dds-profiles", profiles)->group("")->check(CLI::ExistingFile);
  try {
    app.parse(argc, argv);
    if (role.empty()) {
      for (const auto& name : o.cases) {
        if (!find_case(name)) {
          throw CLI::ValidationError(
              "--cases", "unknown case '" + name + "', expected one of " + case_names());
        }
      }
      if (o.cases.empty()) throw CLI::ValidationError("--cases", "no case given");
    } else if (!find_case(one_case)) {
      throw CLI::ValidationError("--case", "unknown case '" + one_case + "'");
    }
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints the help, or the error
    return code == 0 ? 0 : 2;
  }

  try {
    vigor::runtime::setup_logging(role.empty() ? "bench_two_host" : "bench_two_host." + role,
                                  o.log_level);
    StopSignal::install();
    if (!role.empty()) {
      const EndpointOptions options{o.domain_id, profiles, o.seconds, o.warmup_seconds};
      return role == "send" ? run_sender(*find_case(one_case), options)
                            : run_receiver(*find_case(one_case), options);
    }
    return orchestrate(o);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
