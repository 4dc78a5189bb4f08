// Issue 16: the two-host network of the vision/control tests, judged by measurement: UDP echoes
// between the hosts (vigor_udp_probe) through the router, with the link cut, with random loss
// (nftables numgen) and with delay and reordering (vigor_link_delay on a TUN on the forwarding
// path). Bounds are statistical, wide enough for any machine speed: the delays are the tool's
// draws, not the machine's, and the loss fractions depend on counts only.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "vigor/runtime/process.hpp"
#include "vigor/test/output_lines.hpp"
#include "vigor/test/run_command.hpp"
#include "vigor/test/test_env.hpp"
#include "vigor/test/two_host_network.hpp"

using namespace std::chrono_literals;
using vigor::test::CounterValue;
using vigor::test::LinkDelay;
using vigor::test::TwoHostNetwork;
using vigor::test::TwoHostNetworkOptions;

namespace {

constexpr const char* kPrefix = "vigor-thn";  // fixed: a crashed run's leftovers go next time
constexpr int kSubnet = 231;

struct Probe {
  long sent = 0, received = 0, reordered = 0;
  double rtt_min = 0, rtt_p50 = 0, rtt_max = 0;
  std::string json;
};

TwoHostNetworkOptions options() { return {kPrefix, kSubnet, vigor::test::bin("vigor_link_delay")}; }

std::map<std::string, CounterValue> minus(const std::map<std::string, CounterValue>& after,
                                          const std::map<std::string, CounterValue>& before) {
  auto out = after;
  for (auto& [name, value] : out) {
    const auto it = before.find(name);
    if (it == before.end()) continue;
    value.packets -= it->second.packets;
    value.bytes -= it->second.bytes;
  }
  return out;
}

std::set<std::string> namespaces() {
  std::set<std::string> out;
  std::stringstream lines(vigor::test::run_command({"ip", "netns", "list"}).output);
  for (std::string line; std::getline(lines, line);) out.insert(line.substr(0, line.find(' ')));
  return out;
}

std::string host_links() { return vigor::test::run_command({"ip", "-o", "link", "show"}).output; }

class TwoHostNetworkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const auto why = TwoHostNetwork::unavailable(); !why.empty()) GTEST_SKIP() << why;
    net_ = std::make_unique<TwoHostNetwork>(options());
  }
  void TearDown() override {
    listeners_.clear();
    net_.reset();
  }

  // An echo listener on the control host, for the rest of the test case.
  void listen(int port) {
    auto out = std::make_unique<vigor::test::OutputLines>();
    vigor::runtime::ProcessSpec spec;
    spec.argv = net_->on_control(
        {vigor::test::bin("vigor_udp_probe"), "--listen", std::to_string(port), "--for-s", "240"});
    spec.on_line = out->sink();
    auto child = std::make_unique<vigor::runtime::ChildProcess>(spec);
    ASSERT_TRUE(vigor::test::eventually([&] { return out->contains("listening"); })) << out->dump();
    listeners_.push_back({std::move(out), std::move(child)});
  }

  Probe probe(int port, long count, long size, double interval_ms, double wait_ms = 1000) {
    vigor::test::RunOptions run;
    run.capture_stderr = false;
    run.timeout = 120s;
    const auto result = vigor::test::run_command(
        net_->on_vision({vigor::test::bin("vigor_udp_probe"), "--send",
                         net_->control_address() + ":" + std::to_string(port), "--count",
                         std::to_string(count), "--size", std::to_string(size), "--interval-ms",
                         std::to_string(interval_ms), "--wait-ms", std::to_string(wait_ms)}),
        run);
    EXPECT_EQ(result.exit_code(), 0) << result.output;
    Probe p;
    std::stringstream lines(result.output);
    for (std::string line; std::getline(lines, line);) {
      if (line.empty() || line.front() != '{') continue;
      const auto j = nlohmann::json::parse(line);
      p.sent = j.at("sent");
      p.received = j.at("received");
      p.reordered = j.at("reordered");
      p.rtt_min = j.at("rtt_min_ms");
      p.rtt_p50 = j.at("rtt_p50_ms");
      p.rtt_max = j.at("rtt_max_ms");
      p.json = line;
    }
    EXPECT_EQ(p.sent, count) << result.output;
    // Shown in the log: these are the figures the issue asks about.
    std::cout << "probe " << size << " B x " << count << " every " << interval_ms
              << " ms: " << p.json << std::endl;
    return p;
  }

  struct Listener {
    std::unique_ptr<vigor::test::OutputLines> out;
    std::unique_ptr<vigor::runtime::ChildProcess> child;
  };
  std::unique_ptr<TwoHostNetwork> net_;
  std::vector<Listener> listeners_;
};

// IP over UDP: 8 bytes of UDP header and 20 of IP per datagram; at MTU 1500 a fragment carries
// 1480 bytes of the UDP datagram.
constexpr long kBig = 30000;
constexpr long kBigFragments = (kBig + 8 + 1479) / 1480;  // 21
constexpr long kBigIpBytes = kBig + 8 + 20 * kBigFragments;

TEST_F(TwoHostNetworkTest, EchoesAcrossTheRouterAndCountsWhatCrosses) {
  listen(7411);
  listen(7410);
  auto before = net_->counters();
  auto p = probe(7411, 200, 100, 1);
  EXPECT_EQ(p.received, 200);
  auto d = minus(net_->counters(), before);
  EXPECT_EQ(d["to_control"].packets, 200u);
  EXPECT_EQ(d["to_control"].bytes, 200u * (100 + 28));
  EXPECT_EQ(d["data_to_control"].packets, 200u);  // 7411: odd, a user-data port
  EXPECT_EQ(d["discovery_to_control"].packets, 0u);
  EXPECT_EQ(d["from_control"].packets, 200u);
  // Echoes go to the sender's ephemeral port, whose parity is chance: only the sum is known.
  EXPECT_EQ(d["discovery_from_control"].packets + d["data_from_control"].packets, 200u);
  EXPECT_EQ(d["wire_to_control"].packets, 200u);
  EXPECT_EQ(d["fragments_to_control"].packets, 0u);

  before = net_->counters();
  p = probe(7410, 50, 100, 1);
  EXPECT_EQ(p.received, 50);
  d = minus(net_->counters(), before);
  EXPECT_EQ(d["discovery_to_control"].packets, 50u);  // 7410: even, a discovery port
  EXPECT_EQ(d["data_to_control"].packets, 0u);

  // Fragmented datagrams: one packet each at the sockets, kBigFragments on the wire.
  before = net_->counters();
  const auto router_before = net_->router_counters();
  p = probe(7411, 10, kBig, 20);
  EXPECT_EQ(p.received, 10);
  d = minus(net_->counters(), before);
  EXPECT_EQ(d["to_control"].packets, 10u);
  EXPECT_EQ(d["to_control"].bytes, 10u * (kBig + 28));
  EXPECT_EQ(d["from_control"].packets, 10u);
  EXPECT_EQ(d["data_to_control"].packets, 10u);
  EXPECT_EQ(d["wire_to_control"].packets, 10u * kBigFragments);
  EXPECT_EQ(d["fragments_to_control"].packets, 10u * (kBigFragments - 1));
  EXPECT_EQ(d["wire_from_control"].packets, 10u * kBigFragments);
  EXPECT_EQ(d["fragments_from_control"].packets, 10u * (kBigFragments - 1));
  EXPECT_EQ(d["wire_from_control"].bytes, 10u * kBigIpBytes);  // ingress: IP bytes
  EXPECT_EQ(d["wire_to_control"].bytes, 10u * (kBigIpBytes + 14 * kBigFragments));  // + Ethernet
  const auto r = minus(net_->router_counters(), router_before);
  EXPECT_EQ(r.at("forwarded_from_vision").packets, 10u * kBigFragments);

  // Each host has a /dev/shm of its own, which neither the machine nor the other host sees.
  const std::string name = "vigor-thn-" + std::to_string(getpid());
  ASSERT_EQ(vigor::test::run_command(net_->on_vision({"sh", "-c", "echo x > /dev/shm/" + name}))
                .exit_code(),
            0);
  EXPECT_EQ(
      vigor::test::run_command(net_->on_vision({"test", "-e", "/dev/shm/" + name})).exit_code(), 0);
  EXPECT_FALSE(std::filesystem::exists("/dev/shm/" + name));
  EXPECT_EQ(
      vigor::test::run_command(net_->on_control({"test", "-e", "/dev/shm/" + name})).exit_code(),
      1);
}

TEST_F(TwoHostNetworkTest, LinkDownCutsBothWaysAndUpRestores) {
  listen(7411);
  EXPECT_EQ(probe(7411, 20, 100, 10).received, 20);
  net_->set_link_up(false);
  EXPECT_EQ(probe(7411, 20, 100, 10, 500).received, 0);
  net_->set_link_up(true);
  // All arrive, the first ones late by up to a second: the vision host's ARP for the router went
  // unanswered while the link was down, and its next try (every second) resolves it.
  EXPECT_EQ(probe(7411, 20, 100, 10, 1500).received, 20);
}

TEST_F(TwoHostNetworkTest, LossOneInTenOnDatagramsAndOnFragments) {
  listen(7411);
  net_->set_loss_one_in(10);

  // Small datagrams: each pass loses 1 in 10, a round trip survives 0.9^2 = 0.81.
  auto before = net_->router_counters();
  const long n = 2000;
  auto p = probe(7411, n, 64, 0.5);
  auto r = minus(net_->router_counters(), before);
  const double survived = static_cast<double>(p.received) / n;
  std::cout << "small datagrams: round trips survived " << survived << ", router dropped "
            << r["loss_dropped"].packets << " of "
            << r["forwarded_from_vision"].packets + r["forwarded_from_control"].packets
            << std::endl;
  EXPECT_GT(survived, 0.74);  // 0.81 +- 8 standard deviations
  EXPECT_LT(survived, 0.88);
  EXPECT_EQ(r["forwarded_from_vision"].packets, static_cast<uint64_t>(n));
  const double offered =
      static_cast<double>(r["forwarded_from_vision"].packets + r["forwarded_from_control"].packets);
  EXPECT_NEAR(static_cast<double>(r["loss_dropped"].packets) / offered, 0.1, 0.03);

  // 30000-byte datagrams, 21 fragments each. The router's forward hook sees every fragment on
  // its own (21 per datagram counted there), so the rule drops fragments: a datagram arrives
  // whole with 0.9^21 = 0.11 one way, a round trip 0.9^42 = 0.012 (datagram-level loss would
  // have given 0.81). A receiver holds an incomplete datagram for ipfrag_time (30 s) within
  // ipfrag_high_thresh (4 MB a namespace), past which it drops every new fragment: about 100
  // such datagrams fill it, as they would fill a real host's. Raised here, test hosts only, so
  // that enough datagrams can be sent for the fractions to mean something.
  for (const auto& argv :
       {net_->on_vision({"sh", "-c", "echo 268435456 > /proc/sys/net/ipv4/ipfrag_high_thresh"}),
        net_->on_control({"sh", "-c", "echo 268435456 > /proc/sys/net/ipv4/ipfrag_high_thresh"})}) {
    ASSERT_EQ(vigor::test::run_command(argv).exit_code(), 0);
  }
  before = net_->router_counters();
  const long big = 300;
  p = probe(7411, big, kBig, 5);
  r = minus(net_->router_counters(), before);
  EXPECT_EQ(r["forwarded_from_vision"].packets, static_cast<uint64_t>(big * kBigFragments));
  // What the control host reassembled and echoed: one way through the lossy router.
  const double one_way =
      static_cast<double>(r["forwarded_from_control"].packets) / kBigFragments / big;
  const double fragment_loss =
      static_cast<double>(r["loss_dropped"].packets) /
      static_cast<double>(r["forwarded_from_vision"].packets + r["forwarded_from_control"].packets);
  std::cout << "30000-byte datagrams: one way survived " << one_way
            << " (0.9^21 = " << std::pow(0.9, 21) << "), round trips " << p.received << " of "
            << big << " (0.9^42 = " << std::pow(0.9, 42) << "), fragments dropped " << fragment_loss
            << std::endl;
  EXPECT_NEAR(fragment_loss, 0.1, 0.03);
  EXPECT_GT(one_way, 0.04);   // 0.109 - 3.8 standard deviations
  EXPECT_LT(one_way, 0.20);   //       + 5
  EXPECT_LT(p.received, 15);  // expected 3.6; whole-datagram loss would give 243

  net_->set_loss_one_in(0);
  EXPECT_EQ(probe(7411, 200, 64, 0.5).received, 200);
}

TEST_F(TwoHostNetworkTest, DelayWithJitterAndReordering) {
  listen(7411);
  auto report = net_->set_delay({50, 20, true, 7});
  EXPECT_FALSE(report);
  // Two passes, each uniform in [30, 70] ms: the round trip is triangular on [60, 140] ms with
  // its median at 100.
  auto p = probe(7411, 400, 64, 10);
  EXPECT_EQ(p.received, 400);
  EXPECT_NEAR(p.rtt_p50, 100, 8);
  EXPECT_GE(p.rtt_min, 60 - 0.5);  // the tool never releases early
  EXPECT_LE(p.rtt_max, 140 + 40);  // late only by the machine's scheduling
  // 1 ms apart with 40 ms of spread: most packets overtake or are overtaken.
  p = probe(7411, 500, 64, 1);
  EXPECT_EQ(p.received, 500);
  EXPECT_GT(p.reordered, 50);

  report = net_->set_delay({50, 20, false, 7});
  ASSERT_TRUE(report);
  std::cout << "vigor_link_delay with --reorder: " << report->json << std::endl;
  EXPECT_EQ(report->packets, 2u * 900);  // the echoes only: nothing else is forwarded
  EXPECT_EQ(report->dropped, 0u);
  EXPECT_GT(report->reordered, 0u);

  p = probe(7411, 500, 64, 1);
  EXPECT_EQ(p.received, 500);
  EXPECT_EQ(p.reordered, 0);
  EXPECT_GE(p.rtt_min, 60 - 0.5);
  report = net_->set_delay({});
  ASSERT_TRUE(report);
  std::cout << "vigor_link_delay without --reorder: " << report->json << std::endl;
  EXPECT_EQ(report->reordered, 0u);
  EXPECT_EQ(report->packets, 2u * 500);

  // Routed straight again.
  p = probe(7411, 50, 64, 1);
  EXPECT_EQ(p.received, 50);
  EXPECT_LT(p.rtt_p50, 30);
}

TEST(TwoHostNetwork, DestructorLeavesNothingBehind) {
  if (const auto why = TwoHostNetwork::unavailable(); !why.empty()) GTEST_SKIP() << why;
  const auto links_before = host_links();
  // A leftover of the same prefix (as a crashed run leaves) is cleared first.
  ASSERT_EQ(vigor::test::run_command({"ip", "netns", "add", std::string(kPrefix) + "-router"})
                .exit_code(),
            0);
  auto net = std::make_unique<TwoHostNetwork>(options());
  EXPECT_TRUE(namespaces().count(net->vision_namespace()));
  net->set_delay({5, 1, false, 1});
  vigor::runtime::ProcessSpec spec;
  spec.argv = net->on_vision({"sleep", "300"});
  vigor::runtime::ChildProcess sleeper(spec);  // the caller's: the destructor kills it anyway
  // Every process in the three namespaces: the holders, the delay tool, the sleeper.
  std::vector<pid_t> pids;
  for (const auto& ns :
       {net->vision_namespace(), net->router_namespace(), net->control_namespace()}) {
    std::stringstream lines(vigor::test::run_command({"ip", "netns", "pids", ns}).output);
    for (std::string line; std::getline(lines, line);) pids.push_back(std::stoi(line));
  }
  EXPECT_EQ(pids.size(), 4u);
  net.reset();

  for (const auto* ns : {"-vision", "-router", "-control"}) {
    EXPECT_FALSE(namespaces().count(kPrefix + std::string(ns))) << ns;
  }
  const auto status = sleeper.wait_for(5s);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->signal, SIGKILL);
  for (const pid_t pid : pids) {
    EXPECT_FALSE(std::filesystem::exists("/proc/" + std::to_string(pid))) << pid;
  }
  // No veth end or TUN moved into the machine's own namespace.
  EXPECT_EQ(host_links(), links_before);
}

TEST(LinkDelayTool, RefusesBadFlags) {
  const auto tool = vigor::test::bin("vigor_link_delay");
  auto r = vigor::test::run_command({tool, "--tun", "x", "--delay-ms", "10", "--jitter-ms", "20"});
  EXPECT_EQ(r.exit_code(), 2) << r.output;
  EXPECT_NE(r.output.find("--jitter-ms"), std::string::npos) << r.output;
  r = vigor::test::run_command({tool, "--tun", "x", "--delay-ms=-1"});
  EXPECT_EQ(r.exit_code(), 2) << r.output;
  EXPECT_NE(r.output.find("--delay-ms"), std::string::npos) << r.output;
  r = vigor::test::run_command({tool, "--tun", "x", "--max-queue", "0"});
  EXPECT_EQ(r.exit_code(), 2) << r.output;
  r = vigor::test::run_command({tool, "--delay-ms", "1"});  // no --tun
  EXPECT_EQ(r.exit_code(), 2) << r.output;
  r = vigor::test::run_command({tool, "--help"});
  EXPECT_EQ(r.exit_code(), 0) << r.output;
  EXPECT_NE(r.output.find("--reorder"), std::string::npos) << r.output;
  r = vigor::test::run_command(
      {vigor::test::bin("vigor_udp_probe"), "--listen", "1", "--send", "127.0.0.1:1"});
  EXPECT_EQ(r.exit_code(), 2) << r.output;
}

}  // namespace
