#include "vigor/test/two_host_network.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "vigor/runtime/process.hpp"
#include "vigor/test/output_lines.hpp"
#include "vigor/test/run_command.hpp"

namespace vigor::test {

namespace {

using namespace std::chrono_literals;

// Interface names inside the namespaces: fixed, since each namespace has its own.
constexpr const char* kVisionVeth = "to-router";  // in vision, and in control
constexpr const char* kRouterToVision = "to-vision";
constexpr const char* kRouterToControl = "to-control";
constexpr const char* kTun = "delay";
constexpr const char* kTunTable = "100";
constexpr const char* kTable = "vigor_two_host";
constexpr const char* kWireTable = "vigor_two_host_wire";

std::string join(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) {
    if (!s.empty()) s += ' ';
    s += a.find_first_of(" \n'\"{}") == std::string::npos ? a : "'" + a + "'";
  }
  return s;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

// Runs a short command to its end; throws naming it and what it printed when it fails.
std::string run(const std::vector<std::string>& argv) {
  RunOptions options;
  options.timeout = 30s;
  const auto result = run_command(argv, options);
  if (result.exit_code() != 0) {
    throw std::runtime_error(
        "`" + join(argv) + "` failed (" +
        (result.timed_out ? std::string("timed out after 30 s") : result.status.describe()) +
        "): " + trim(result.output));
  }
  return result.output;
}

std::vector<std::string> in_ns(const std::string& ns, std::vector<std::string> argv) {
  argv.insert(argv.begin(), {"ip", "netns", "exec", ns});
  return argv;
}

// nft takes a whole script as one argument, newlines included: one call, one transaction.
void nft(const std::string& ns, const std::string& script) { run(in_ns(ns, {"nft", script})); }

void write_sysctls(const std::string& ns,
                   const std::vector<std::pair<std::string, std::string>>& kv) {
  std::string script = "set -e";
  for (const auto& [key, value] : kv) script += "; echo " + value + " > /proc/sys/" + key;
  run(in_ns(ns, {"sh", "-c", script}));
}

bool in_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/sbin:/usr/bin:/sbin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    if (!dir.empty() && access((dir + "/" + program).c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::vector<std::string> namespaces_now() {
  std::vector<std::string> out;
  std::stringstream lines(run({"ip", "netns", "list"}));
  for (std::string line; std::getline(lines, line);) {
    const auto space = line.find(' ');
    out.push_back(line.substr(0, space));  // "name (id: 3)"
  }
  return out;
}

std::vector<pid_t> pids_in(const std::string& ns) {
  std::vector<pid_t> out;
  std::stringstream lines(run({"ip", "netns", "pids", ns}));
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty()) out.push_back(static_cast<pid_t>(std::stol(line)));
  }
  return out;
}

// A namespace outlives its name while a process is in it: kill them all before deleting it.
void remove_namespace(const std::string& ns) {
  const auto until = std::chrono::steady_clock::now() + 10s;
  for (;;) {
    const auto pids = pids_in(ns);
    if (pids.empty()) break;
    if (std::chrono::steady_clock::now() > until) {
      throw std::runtime_error("processes still in namespace " + ns + " after SIGKILL");
    }
    for (const pid_t pid : pids) ::kill(pid, SIGKILL);
    std::this_thread::sleep_for(20ms);
  }
  run({"ip", "netns", "del", ns});
}

std::string read_comm(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/comm");
  std::string comm;
  std::getline(in, comm);
  return comm;
}

std::map<std::string, CounterValue> read_counters(const std::string& ns) {
  const auto json = nlohmann::json::parse(run(in_ns(ns, {"nft", "-j", "list", "counters"})));
  std::map<std::string, CounterValue> out;
  for (const auto& item : json.at("nftables")) {
    if (!item.contains("counter")) continue;
    const auto& c = item["counter"];
    out[c.at("name").get<std::string>()] = {c.at("packets").get<uint64_t>(),
                                            c.at("bytes").get<uint64_t>()};
  }
  return out;
}

}  // namespace

struct TwoHostNetwork::Impl {
  TwoHostNetworkOptions options;
  std::string vision_ns, router_ns, control_ns;
  std::string subnet_a, subnet_b;  // "10.N.1", "10.N.2"
  std::unique_ptr<runtime::ChildProcess> vision_holder, control_holder;
  std::unique_ptr<OutputLines> vision_holder_out, control_holder_out;
  std::unique_ptr<runtime::ChildProcess> delay_tool;
  std::unique_ptr<OutputLines> delay_out;
  bool routed_through_tun = false;

  std::vector<std::string> all_ns() const { return {vision_ns, router_ns, control_ns}; }

  void build();
  void teardown() noexcept;
  void route_through_tun(bool on);
  std::optional<LinkDelayReport> stop_delay_tool();
  std::unique_ptr<runtime::ChildProcess> start_holder(const std::string& ns,
                                                      std::unique_ptr<OutputLines>& out);
};

std::string TwoHostNetwork::unavailable() {
  if (geteuid() != 0)
    return "needs root for network namespaces (euid " + std::to_string(geteuid()) + ")";
  for (const char* program : {"ip", "nft", "nsenter", "unshare", "mount", "sh", "sleep"}) {
    if (!in_path(program)) return std::string("no `") + program + "` in PATH";
  }
  if (access("/dev/net/tun", R_OK | W_OK) != 0) return "no /dev/net/tun (for the link delay)";
  return "";
}

TwoHostNetwork::TwoHostNetwork(TwoHostNetworkOptions options) : impl_(std::make_unique<Impl>()) {
  const auto& p = options.prefix;
  if (p.empty() || p.size() > 32 || !std::all_of(p.begin(), p.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_';
      })) {
    throw std::invalid_argument("TwoHostNetwork: prefix '" + p +
                                "' must be 1-32 letters, digits, '-' or '_'");
  }
  if (options.subnet_octet < 1 || options.subnet_octet > 254) {
    throw std::invalid_argument("TwoHostNetwork: subnet_octet " +
                                std::to_string(options.subnet_octet) + " is not in 1..254");
  }
  auto& m = *impl_;
  m.options = std::move(options);
  m.vision_ns = m.options.prefix + "-vision";
  m.router_ns = m.options.prefix + "-router";
  m.control_ns = m.options.prefix + "-control";
  m.subnet_a = "10." + std::to_string(m.options.subnet_octet) + ".1";
  m.subnet_b = "10." + std::to_string(m.options.subnet_octet) + ".2";
  try {
    m.build();
  } catch (...) {
    m.teardown();
    throw;
  }
}

TwoHostNetwork::~TwoHostNetwork() { impl_->teardown(); }

void TwoHostNetwork::Impl::build() {
  const auto existing = namespaces_now();
  for (const auto& ns : all_ns()) {
    if (std::find(existing.begin(), existing.end(), ns) != existing.end()) remove_namespace(ns);
  }
  for (const auto& ns : all_ns()) {
    run({"ip", "netns", "add", ns});
    // Multicast on lo: Fast DDS discovery within one host.
    run({"ip", "-n", ns, "link", "set", "lo", "up", "multicast", "on"});
  }
  // Before any interface exists, so that they all take the defaults. rp_filter off: a packet
  // that the delay tool writes back comes in on the TUN, not on the veth its source lies behind,
  // and strict reverse-path filtering would drop it.
  write_sysctls(router_ns, {{"net/ipv4/ip_forward", "1"},
                            {"net/ipv4/conf/all/rp_filter", "0"},
                            {"net/ipv4/conf/default/rp_filter", "0"}});
  // Made inside the namespaces (ip -n): no interface ever appears in the host's namespace.
  run({"ip", "-n", vision_ns, "link", "add", kVisionVeth, "type", "veth", "peer", "name",
       kRouterToVision, "netns", router_ns});
  run({"ip", "-n", control_ns, "link", "add", kVisionVeth, "type", "veth", "peer", "name",
       kRouterToControl, "netns", router_ns});
  run({"ip", "-n", vision_ns, "addr", "add", subnet_a + ".2/24", "dev", kVisionVeth});
  run({"ip", "-n", router_ns, "addr", "add", subnet_a + ".1/24", "dev", kRouterToVision});
  run({"ip", "-n", control_ns, "addr", "add", subnet_b + ".2/24", "dev", kVisionVeth});
  run({"ip", "-n", router_ns, "addr", "add", subnet_b + ".1/24", "dev", kRouterToControl});
  for (const auto& [ns, dev] :
       std::vector<std::pair<std::string, std::string>>{{vision_ns, kVisionVeth},
                                                        {router_ns, kRouterToVision},
                                                        {router_ns, kRouterToControl},
                                                        {control_ns, kVisionVeth}}) {
    run({"ip", "-n", ns, "link", "set", dev, "up"});
  }
  run({"ip", "-n", vision_ns, "route", "add", "default", "via", subnet_a + ".1"});
  run({"ip", "-n", control_ns, "route", "add", "default", "via", subnet_b + ".1"});

  // The delay path: forwarded packets are policy-routed into the TUN (set_delay adds the rules),
  // the tool writes them back, and they come in again with iif=delay, which no rule matches: the
  // main table sends them out of the right veth.
  run({"ip", "-n", router_ns, "tuntap", "add", "dev", kTun, "mode", "tun"});
  // No IPv6 on the TUN: its own router solicitations and MLD reports would go into the tool
  // with the forwarded packets.
  run(in_ns(router_ns, {"sh", "-c",
                        std::string("f=/proc/sys/net/ipv6/conf/") + kTun +
                            "/disable_ipv6; [ ! -e $f ] || echo 1 > $f"}));
  run({"ip", "-n", router_ns, "link", "set", kTun, "up"});

  // Router: what reaches it to be forwarded, before the loss rule, which drops in chain `loss`.
  // Matching the veths (iifname) counts and drops a packet once, not again when the delay tool
  // writes it back through the TUN.
  const std::string t = std::string("inet ") + kTable;
  nft(router_ns, "add table " + t + "\n" +                               //
                     "add counter " + t + " forwarded_from_vision\n" +   //
                     "add counter " + t + " forwarded_from_control\n" +  //
                     "add counter " + t + " loss_dropped\n" +            //
                     "add chain " + t + " loss\n" +                      //
                     "add chain " + t +                                  //
                     " forward { type filter hook forward priority 0; policy accept; }\n" +
                     "add rule " + t + " forward iifname \"" + kRouterToVision +
                     "\" counter name forwarded_from_vision\n" +  //
                     "add rule " + t + " forward iifname \"" + kRouterToControl +
                     "\" counter name forwarded_from_control\n" +  //
                     "add rule " + t + " forward iifname { \"" + kRouterToVision + "\", \"" +
                     kRouterToControl + "\" } jump loss\n");

  // Vision: datagrams at the sockets (output/input: whole datagrams, the kernel fragments after
  // output and reassembles before input) and packets on the wire (netdev egress/ingress on the
  // veth: each fragment).
  const std::string c = subnet_b + ".2";
  std::string s = "add table " + t + "\n";
  for (const auto* name : {"to_control", "from_control", "discovery_to_control", "data_to_control",
                           "discovery_from_control", "data_from_control"}) {
    s += "add counter " + t + " " + name + "\n";
  }
  s += "add chain " + t + " output { type filter hook output priority 0; policy accept; }\n";
  s += "add chain " + t + " input { type filter hook input priority 0; policy accept; }\n";
  for (const auto& [chain, match, dir] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"output", "ip daddr " + c, "to_control"}, {"input", "ip saddr " + c, "from_control"}}) {
    s += "add rule " + t + " " + chain + " " + match + " counter name " + dir + "\n";
    s += "add rule " + t + " " + chain + " " + match +
         " udp dport >= 7400 udp dport & 1 == 0 counter name discovery_" + dir + "\n";
    s += "add rule " + t + " " + chain + " " + match +
         " udp dport >= 7400 udp dport & 1 == 1 counter name data_" + dir + "\n";
  }
  const std::string w = std::string("netdev ") + kWireTable;
  s += "add table " + w + "\n";
  for (const auto* name :
       {"wire_to_control", "wire_from_control", "fragments_to_control", "fragments_from_control"}) {
    s += "add counter " + w + " " + name + "\n";
  }
  for (const auto& [hook, match, dir] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"egress", "ip daddr " + c, "to_control"},
           {"ingress", "ip saddr " + c, "from_control"}}) {
    s += "add chain " + w + " " + hook + " { type filter hook " + hook + " device \"" +
         kVisionVeth + "\" priority 0; policy accept; }\n";
    s += "add rule " + w + " " + hook + " " + match + " counter name wire_" + dir + "\n";
    s += "add rule " + w + " " + hook + " " + match +
         " ip frag-off & 0x1fff != 0 counter name fragments_" + dir + "\n";
  }
  nft(vision_ns, s);

  vision_holder = start_holder(vision_ns, vision_holder_out);
  control_holder = start_holder(control_ns, control_holder_out);
}

// A process that only holds the namespaces of a host: its network namespace, and a mount
// namespace of its own (private: nothing mounted in it shows on the machine, nor the reverse)
// with a fresh tmpfs on /dev/shm. `ip netns exec`, `unshare` without --fork and `exec sleep` all
// exec in place, so the pid we hold is the sleeping process itself.
std::unique_ptr<runtime::ChildProcess> TwoHostNetwork::Impl::start_holder(
    const std::string& ns, std::unique_ptr<OutputLines>& out) {
  out = std::make_unique<OutputLines>();
  runtime::ProcessSpec spec;
  spec.argv = in_ns(ns, {"unshare", "--mount", "--propagation", "private", "sh", "-c",
                         "mount -t tmpfs -o mode=1777 tmpfs /dev/shm && exec sleep infinity"});
  spec.on_line = out->sink();
  // A test that crashes takes its hosts along (the namespaces' names stay until the next run of
  // the same prefix removes them).
  spec.stop_with_parent = true;
  auto holder = std::make_unique<runtime::ChildProcess>(spec);
  const auto until = std::chrono::steady_clock::now() + 10s;
  while (read_comm(holder->pid()) != "sleep") {
    if (auto status = holder->poll()) {
      throw std::runtime_error("host holder `" + join(spec.argv) + "` ended (" +
                               status->describe() + "): " + trim(out->dump()));
    }
    if (std::chrono::steady_clock::now() > until) {
      throw std::runtime_error("host holder `" + join(spec.argv) +
                               "` not ready after 10 s: " + trim(out->dump()));
    }
    std::this_thread::sleep_for(5ms);
  }
  return holder;
}

void TwoHostNetwork::Impl::route_through_tun(bool on) {
  for (const auto* dev : {kRouterToVision, kRouterToControl}) {
    run({"ip", "-n", router_ns, "rule", on ? "add" : "del", "iif", dev, "lookup", kTunTable, "pref",
         "100"});
  }
  routed_through_tun = on;
}

std::optional<LinkDelayReport> TwoHostNetwork::Impl::stop_delay_tool() {
  if (!delay_tool) return std::nullopt;
  const auto status = delay_tool->stop(5000ms);
  delay_tool.reset();  // joins the reader: every line is in
  std::string line;
  for (const auto& l : delay_out->get()) {
    if (!l.empty() && l.front() == '{') line = l;
  }
  if (!status.success() || line.empty()) {
    throw std::runtime_error("vigor_link_delay ended with " + status.describe() +
                             ", printed: " + trim(delay_out->dump()));
  }
  const auto json = nlohmann::json::parse(line);
  LinkDelayReport report;
  report.packets = json.at("packets").get<uint64_t>();
  report.dropped = json.at("dropped").get<uint64_t>();
  report.reordered = json.at("reordered").get<uint64_t>();
  report.max_queue = json.at("max_queue").get<uint64_t>();
  report.json = line;
  return report;
}

void TwoHostNetwork::Impl::teardown() noexcept {
  const auto warn = [](const std::exception& e) {
    std::cerr << "TwoHostNetwork teardown: " << e.what() << std::endl;
  };
  try {
    if (routed_through_tun) route_through_tun(false);
  } catch (const std::exception& e) {
    warn(e);
  }
  try {
    stop_delay_tool();
  } catch (const std::exception& e) {
    warn(e);
  }
  delay_tool.reset();
  std::vector<std::string> existing;
  try {
    existing = namespaces_now();
  } catch (const std::exception& e) {
    warn(e);
  }
  for (const auto& ns : all_ns()) {
    if (std::find(existing.begin(), existing.end(), ns) == existing.end()) continue;
    try {
      remove_namespace(ns);
    } catch (const std::exception& e) {
      warn(e);
    }
  }
  vision_holder.reset();  // reaped (killed above, or now)
  control_holder.reset();
}

std::string TwoHostNetwork::vision_address() const { return impl_->subnet_a + ".2"; }
std::string TwoHostNetwork::control_address() const { return impl_->subnet_b + ".2"; }
std::string TwoHostNetwork::vision_namespace() const { return impl_->vision_ns; }
std::string TwoHostNetwork::router_namespace() const { return impl_->router_ns; }
std::string TwoHostNetwork::control_namespace() const { return impl_->control_ns; }
pid_t TwoHostNetwork::vision_pid() const { return impl_->vision_holder->pid(); }
pid_t TwoHostNetwork::control_pid() const { return impl_->control_holder->pid(); }

namespace {
// --wd=.: the caller's working directory (a ChildProcess's working_directory included), which
// entering a mount namespace would otherwise reset to its root.
std::vector<std::string> entering(pid_t pid, std::vector<std::string> argv) {
  argv.insert(argv.begin(), {"nsenter", "-t", std::to_string(pid), "-n", "-m", "--wd=.", "--"});
  return argv;
}
}  // namespace

std::vector<std::string> TwoHostNetwork::on_vision(std::vector<std::string> argv) const {
  return entering(vision_pid(), std::move(argv));
}
std::vector<std::string> TwoHostNetwork::on_control(std::vector<std::string> argv) const {
  return entering(control_pid(), std::move(argv));
}

void TwoHostNetwork::set_link_up(bool up) {
  auto& m = *impl_;
  for (const auto* dev : {kRouterToVision, kRouterToControl}) {
    run({"ip", "-n", m.router_ns, "link", "set", dev, up ? "up" : "down"});
  }
  if (!up) return;
  // Returns once all four ends say UP (the kernel's link watch takes its time over it).
  const std::vector<std::pair<std::string, std::string>> ends = {{m.vision_ns, kVisionVeth},
                                                                 {m.router_ns, kRouterToVision},
                                                                 {m.router_ns, kRouterToControl},
                                                                 {m.control_ns, kVisionVeth}};
  const auto until = std::chrono::steady_clock::now() + 10s;
  for (const auto& [ns, dev] : ends) {
    while (nlohmann::json::parse(run({"ip", "-n", ns, "-j", "link", "show", "dev", dev}))
               .at(0)
               .value("operstate", "") != "UP") {
      if (std::chrono::steady_clock::now() > until) {
        throw std::runtime_error("set_link_up: " + dev + " in " + ns + " not UP after 10 s");
      }
      std::this_thread::sleep_for(10ms);
    }
  }
}

void TwoHostNetwork::set_loss_one_in(int n) {
  if (n < 0) throw std::invalid_argument("set_loss_one_in(" + std::to_string(n) + "): n >= 0");
  const std::string t = std::string("inet ") + kTable;
  std::string s = "flush chain " + t + " loss\n";
  if (n > 0) {
    s += "add rule " + t + " loss numgen random mod " + std::to_string(n) +
         " 0 counter name loss_dropped drop\n";
  }
  nft(impl_->router_ns, s);
}

std::optional<LinkDelayReport> TwoHostNetwork::set_delay(const LinkDelay& d) {
  if (!(d.mean_ms >= 0) || !(d.jitter_ms >= 0) || (d.mean_ms > 0 && d.jitter_ms > d.mean_ms) ||
      d.max_queue < 1) {
    throw std::invalid_argument(
        "set_delay: want mean_ms >= 0, 0 <= jitter_ms <= mean_ms, "
        "max_queue >= 1 (mean " +
        std::to_string(d.mean_ms) + ", jitter " + std::to_string(d.jitter_ms) + ")");
  }
  auto& m = *impl_;
  // Straight routing first: while the tool is replaced, packets pass undelayed, not into a TUN
  // that nothing reads.
  if (m.routed_through_tun) m.route_through_tun(false);
  auto report = m.stop_delay_tool();
  if (d.mean_ms == 0) return report;
  if (m.options.delay_tool.empty()) {
    throw std::invalid_argument("set_delay: TwoHostNetworkOptions::delay_tool is empty");
  }
  runtime::ProcessSpec spec;
  spec.argv = in_ns(m.router_ns,
                    {m.options.delay_tool, "--tun", kTun, "--delay-ms", std::to_string(d.mean_ms),
                     "--jitter-ms", std::to_string(d.jitter_ms), "--seed", std::to_string(d.seed),
                     "--max-queue", std::to_string(d.max_queue)});
  if (d.reorder) spec.argv.push_back("--reorder");
  m.delay_out = std::make_unique<OutputLines>();
  spec.on_line = m.delay_out->sink();
  spec.capture_stderr = false;  // its log to the test's stderr, its JSON to us
  spec.stop_with_parent = true;
  m.delay_tool = std::make_unique<runtime::ChildProcess>(spec);
  // The TUN has carrier once the tool has attached to it; before, the kernel drops what is
  // routed into it.
  const auto until = std::chrono::steady_clock::now() + 10s;
  for (;;) {
    if (auto status = m.delay_tool->poll()) {
      m.delay_tool.reset();
      throw std::runtime_error("`" + join(spec.argv) + "` ended (" + status->describe() +
                               "): " + trim(m.delay_out->dump()));
    }
    const auto link =
        nlohmann::json::parse(run({"ip", "-n", m.router_ns, "-j", "link", "show", "dev", kTun}));
    const auto& flags = link.at(0).at("flags");
    if (std::find(flags.begin(), flags.end(), "LOWER_UP") != flags.end()) break;
    if (std::chrono::steady_clock::now() > until) {
      throw std::runtime_error("`" + join(spec.argv) + "` did not attach to " + kTun +
                               " within 10 s");
    }
    std::this_thread::sleep_for(10ms);
  }
  run({"ip", "-n", m.router_ns, "route", "replace", "default", "dev", kTun, "table", kTunTable});
  m.route_through_tun(true);
  return report;
}

std::map<std::string, CounterValue> TwoHostNetwork::counters() const {
  return read_counters(impl_->vision_ns);
}

std::map<std::string, CounterValue> TwoHostNetwork::router_counters() const {
  return read_counters(impl_->router_ns);
}

}  // namespace vigor::test
