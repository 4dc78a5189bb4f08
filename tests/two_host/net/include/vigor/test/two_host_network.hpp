#pragma once
// "Two hosts in one machine" for the tests that run the vision PC and the control PC apart, with
// faults between them: three network namespaces,
//
//   <prefix>-vision  10.N.1.2 ── 10.N.1.1  <prefix>-router  10.N.2.1 ── 10.N.2.2  <prefix>-control
//
// joined by veth pairs, the router forwarding between them. Faults are made on the router, on
// the path itself: the hosts keep talking to each other's own addresses, as DDS discovery
// expects (a relay at an address of its own would be routed around once the peers learnt each
// other's locators). This kernel has no sch_netem and no NFQUEUE, so delay is a userspace tool
// (vigor_link_delay) on a TUN device into which policy routing sends every forwarded packet, and
// loss is an nftables `numgen` rule.
//
// Each host is a long-lived holder process in its namespace with a /dev/shm of its own: Fast DDS
// takes the shared-memory transport whenever two participants look like one host, and a shared
// /dev/shm would let the two "hosts" talk past the network under test. Run a program on a host
// through on_vision()/on_control(), which enter the holder's network and mount namespaces.
//
// IP multicast is not forwarded between the hosts (nothing routes multicast on the router), as
// between two subnets of a real cell: DDS discovery across them needs unicast initial peers.
//
// Everything is inside the namespaces that the constructor makes and the destructor removes; the
// host's own interfaces are never touched. Needs root; unavailable() says why not.
#include <sys/types.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vigor::test {

struct TwoHostNetworkOptions {
  // Names the namespaces (<prefix>-vision, ...). Letters, digits, '-' and '_', at most 32: one per
  // test, since a leftover of the same prefix is removed, whoever made it.
  std::string prefix;
  // N of the subnets 10.N.1.0/24 (vision side) and 10.N.2.0/24 (control side), 1..254. The
  // namespaces keep parallel tests apart anyway; a distinct N keeps their logs unambiguous.
  int subnet_octet = 0;
  // Path of vigor_link_delay; needed only by set_delay().
  std::string delay_tool;
};

struct LinkDelay {
  double mean_ms = 0;    // 0: no delay, packets routed straight
  double jitter_ms = 0;  // each packet, each direction: uniform in [mean - jitter, mean + jitter]
  // false: a packet never leaves before the previous one of its direction (as on a real link,
  // which only delays); true: each packet's own draw decides, so packets are reordered.
  bool reorder = false;
  unsigned seed = 1;
  int max_queue = 10000;  // packets held at most; more are dropped (and counted)
};

struct CounterValue {
  uint64_t packets = 0;
  uint64_t bytes = 0;
};

// What vigor_link_delay reported when it was stopped.
struct LinkDelayReport {
  uint64_t packets = 0;    // read from the TUN, both directions
  uint64_t dropped = 0;    // beyond max_queue
  uint64_t reordered = 0;  // released after a later packet of the same direction
  uint64_t max_queue = 0;  // the most packets held at once
  std::string json;        // the tool's line as it printed it
};

class TwoHostNetwork {
 public:
  // "" when the network can be built here, otherwise why not, for GTEST_SKIP: not root, no `ip`,
  // `nft`, `nsenter`, `unshare` or `mount`, no /dev/net/tun.
  static std::string unavailable();

  // Builds the network (after removing any leftover of the same prefix). Throws
  // std::runtime_error naming the command that failed and what it printed; what was built by
  // then is removed again.
  explicit TwoHostNetwork(TwoHostNetworkOptions options);
  // Stops the delay tool, kills every process still in the three namespaces (the holders and
  // whatever ran through on_vision/on_control) and deletes the namespaces: nothing is left.
  ~TwoHostNetwork();
  TwoHostNetwork(const TwoHostNetwork&) = delete;
  TwoHostNetwork& operator=(const TwoHostNetwork&) = delete;

  std::string vision_address() const;   // 10.N.1.2
  std::string control_address() const;  // 10.N.2.2
  std::string vision_namespace() const;
  std::string router_namespace() const;
  std::string control_namespace() const;
  pid_t vision_pid() const;  // the holders, whose namespaces make the hosts
  pid_t control_pid() const;

  // argv, prefixed so that it runs on that host: {"nsenter", "-t", pid, "-n", "-m", "--", ...}.
  // For runtime::ChildProcess or run_command; the caller owns what it starts (the destructor
  // kills it anyway).
  std::vector<std::string> on_vision(std::vector<std::string> argv) const;
  std::vector<std::string> on_control(std::vector<std::string> argv) const;

  // false: the router's two veth ends go down, both directions are cut and both hosts' links
  // lose carrier (a pulled cable; sending still succeeds, the packets are dropped). true: up,
  // returning once all four ends are UP. As after a real reconnect, a host whose ARP went
  // unanswered while the link was down resolves it at its next try (once a second), so the
  // first packets after up may wait up to a second (queued, not lost, up to unres_qlen_bytes).
  void set_link_up(bool up);
  // Drops one forwarded packet in n at random (nftables numgen), each direction; 0: no loss.
  // nftables in the router's forward hook sees every IP fragment on its own (no conntrack,
  // hence no defragmentation, in the router's namespace): a datagram of k fragments is lost
  // when any one of them is, 1 - (1 - 1/n)^k, and the drop counter counts fragments. The
  // receiver keeps the rest of a lost datagram for ipfrag_time (30 s) within
  // ipfrag_high_thresh (4 MB per host), past which it drops every new fragment: about 100 lost
  // 30 kB datagrams fill it, as on a real host with the same defaults.
  void set_loss_one_in(int n);
  // mean_ms 0: packets routed straight. Otherwise (re)starts vigor_link_delay in the router
  // and routes every forwarded packet through it. Packets it held when stopped are lost.
  // Returns what the tool it stopped reported, if one ran.
  std::optional<LinkDelayReport> set_delay(const LinkDelay& delay);

  // The named nftables counters of the vision host, for the traffic between it and the control
  // host (cumulative since construction):
  //   to_control, from_control                  datagrams, as the sockets send and receive them
  //                                             (output/input hooks: a fragmented datagram is
  //                                             one packet, counted reassembled)
  //   discovery_to_control, data_to_control,    UDP datagrams to a port >= 7400, by the parity of
  //   discovery_from_control, data_from_control the destination port: RTPS metatraffic
  //                                             (discovery) ports are even in every domain,
  //                                             user-data ports odd
  //   wire_to_control, wire_from_control        IP packets on the vision host's veth (netdev
  //                                             egress/ingress hooks): every fragment counts;
  //                                             egress bytes include the 14-byte Ethernet
  //                                             header, ingress bytes do not
  //   fragments_to_control,                     of those, non-first fragments (no UDP header,
  //   fragments_from_control                    so not in the discovery/data split)
  std::map<std::string, CounterValue> counters() const;
  // The router's counters: forwarded_from_vision, forwarded_from_control (packets arriving on
  // the router's veths to be forwarded, before any loss) and loss_dropped (by set_loss_one_in).
  std::map<std::string, CounterValue> router_counters() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vigor::test
