// vigor_udp_probe: measures a UDP path between the two test hosts of TwoHostNetwork.
//   --listen PORT --for-s S      echoes every datagram to its sender for S seconds
//   --send ADDR:PORT --count N --size BYTES --interval-ms X
//                                sends N numbered, timestamped datagrams and reports the echoes
// Both print JSON to stdout (the listener one line when bound, so that a test knows when to start
// sending, and one when it ends); logs go to stderr.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

constexpr uint32_t kMagic = 0x56494750;  // "VIGP": an echo of ours, not a stray datagram
struct Header {
  uint32_t magic;
  uint32_t pad;
  uint64_t seq;
  int64_t sent_ns;  // steady clock: sender and echo are read on the same machine
};
constexpr size_t kMaxUdp = 65507;

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

int udp_socket() {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  // Large buffers (FORCE: root goes past rmem_max) so that a burst is lost on the path under
  // test, not in this socket.
  const int size = 8 << 20;
  if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &size, sizeof size) != 0) {
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &size, sizeof size);
  }
  if (setsockopt(fd, SOL_SOCKET, SO_SNDBUFFORCE, &size, sizeof size) != 0) {
    setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &size, sizeof size);
  }
  return fd;
}

int listen(int port, double for_s) {
  const int fd = udp_socket();
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    spdlog::error("--listen {}: bind: {}", port, std::strerror(errno));
    return 1;
  }
  std::printf("{\"listening\": %d}\n", port);
  std::fflush(stdout);
  const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(for_s));
  std::vector<uint8_t> buffer(65536);
  uint64_t echoed = 0;
  for (;;) {
    const auto left = until - Clock::now();
    if (left <= Clock::duration::zero()) break;
    pollfd p{fd, POLLIN, 0};
    const int ms = static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(left).count());
    if (poll(&p, 1, ms) <= 0) continue;
    sockaddr_in from{};
    socklen_t from_len = sizeof from;
    const ssize_t n = recvfrom(fd, buffer.data(), buffer.size(), MSG_DONTWAIT,
                               reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) continue;
    if (sendto(fd, buffer.data(), static_cast<size_t>(n), 0, reinterpret_cast<sockaddr*>(&from),
               from_len) == n) {
      ++echoed;
    }
  }
  std::printf("{\"echoed\": %llu}\n", static_cast<unsigned long long>(echoed));
  close(fd);
  return 0;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  return v[i];
}

int send(const std::string& target, long count, long size, double interval_ms, double wait_ms) {
  const auto colon = target.rfind(':');
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  int port = 0;
  try {
    port = colon == std::string::npos ? 0 : std::stoi(target.substr(colon + 1));
  } catch (const std::exception&) {
  }
  if (colon == std::string::npos || port < 1 || port > 65535 ||
      inet_pton(AF_INET, target.substr(0, colon).c_str(), &addr.sin_addr) != 1) {
    spdlog::error("--send {}: want IPV4:PORT", target);
    return 2;
  }
  addr.sin_port = htons(static_cast<uint16_t>(port));
  const int fd = udp_socket();
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    spdlog::error("--send {}: connect: {}", target, std::strerror(errno));
    return 1;
  }

  std::vector<uint8_t> out(static_cast<size_t>(size), 0x5a), in(65536);
  std::vector<bool> seen(static_cast<size_t>(count), false);
  std::vector<double> rtts;
  rtts.reserve(static_cast<size_t>(count));
  long sent = 0, send_errors = 0, reordered = 0, duplicates = 0;
  int64_t highest = -1;
  const auto interval = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double, std::milli>(interval_ms));
  const auto start = Clock::now();
  auto deadline = Clock::time_point::max();

  for (;;) {
    const auto now = Clock::now();
    if (sent < count && now >= start + sent * interval) {
      Header h{kMagic, 0, static_cast<uint64_t>(sent), now_ns()};
      std::memcpy(out.data(), &h, sizeof h);
      // ECONNREFUSED (an ICMP port unreachable from an earlier datagram) and the like: counted,
      // the datagram is lost as on a real path.
      if (::send(fd, out.data(), out.size(), 0) != static_cast<ssize_t>(out.size())) {
        ++send_errors;
      }
      ++sent;
      if (sent == count) {
        deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double, std::milli>(wait_ms));
      }
      continue;
    }
    if (static_cast<long>(rtts.size()) == count || now >= deadline) break;
    const auto next = sent < count ? start + sent * interval : deadline;
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::max(Clock::duration::zero(), next - now));
    timespec ts{static_cast<time_t>(left.count() / 1000000000),
                static_cast<long>(left.count() % 1000000000)};
    pollfd p{fd, POLLIN, 0};
    if (ppoll(&p, 1, &ts, nullptr) <= 0) continue;
    for (;;) {
      const ssize_t n = recv(fd, in.data(), in.size(), MSG_DONTWAIT);
      if (n < 0) break;
      const int64_t at = now_ns();
      Header h{};
      if (static_cast<size_t>(n) < sizeof h) continue;
      std::memcpy(&h, in.data(), sizeof h);
      if (h.magic != kMagic || h.seq >= static_cast<uint64_t>(count)) continue;
      if (seen[h.seq]) {
        ++duplicates;
        continue;
      }
      seen[h.seq] = true;
      rtts.push_back(static_cast<double>(at - h.sent_ns) / 1e6);
      if (static_cast<int64_t>(h.seq) < highest) {
        ++reordered;
      } else {
        highest = static_cast<int64_t>(h.seq);
      }
    }
  }
  close(fd);
  const double min = rtts.empty() ? 0 : *std::min_element(rtts.begin(), rtts.end());
  const double max = rtts.empty() ? 0 : *std::max_element(rtts.begin(), rtts.end());
  std::printf(
      "{\"sent\": %ld, \"received\": %zu, \"rtt_min_ms\": %.3f, \"rtt_p50_ms\": %.3f, "
      "\"rtt_p99_ms\": %.3f, \"rtt_max_ms\": %.3f, \"reordered\": %ld, \"duplicates\": %ld, "
      "\"send_errors\": %ld}\n",
      sent, rtts.size(), min, quantile(rtts, 0.5), quantile(rtts, 0.99), max, reordered, duplicates,
      send_errors);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("vigor_udp_probe"));
  CLI::App app{"vigor_udp_probe: UDP echo listener or round-trip sender, JSON on stdout"};
  int listen_port = 0;
  double for_s = 10;
  std::string target;
  long count = 100;
  long size = 64;
  double interval_ms = 1;
  double wait_ms = 1000;
  auto* listen_opt = app.add_option("--listen", listen_port, "echo on this UDP port");
  app.add_option("--for-s", for_s, "listener: seconds to run");
  auto* send_opt = app.add_option("--send", target, "IPV4:PORT to send to");
  app.add_option("--count", count, "sender: datagrams");
  app.add_option("--size", size, "sender: UDP payload bytes (> 1472 fragments at MTU 1500)");
  app.add_option("--interval-ms", interval_ms, "sender: between two datagrams (0: a burst)");
  app.add_option("--wait-ms", wait_ms, "sender: for the last echoes after the last send");
  listen_opt->excludes(send_opt);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  const auto refuse = [](const std::string& why) {
    spdlog::error("{}", why);
    return 2;
  };
  if (!*listen_opt && !*send_opt) return refuse("give --listen PORT or --send ADDR:PORT");
  try {
    if (*listen_opt) {
      if (listen_port < 1 || listen_port > 65535) return refuse("--listen: a port 1-65535");
      if (!std::isfinite(for_s) || for_s <= 0) return refuse("--for-s must be > 0");
      return listen(listen_port, for_s);
    }
    if (count < 1 || count > 10000000) return refuse("--count: 1 to 10000000");
    if (size < static_cast<long>(sizeof(Header)) || size > static_cast<long>(kMaxUdp)) {
      return refuse("--size: " + std::to_string(sizeof(Header)) + " to " + std::to_string(kMaxUdp) +
                    " bytes");
    }
    if (!std::isfinite(interval_ms) || interval_ms < 0) return refuse("--interval-ms must be >= 0");
    if (!std::isfinite(wait_ms) || wait_ms < 0) return refuse("--wait-ms must be >= 0");
    return send(target, count, size, interval_ms, wait_ms);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
