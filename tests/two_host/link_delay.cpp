// vigor_link_delay: holds every packet that the kernel routes into a TUN device for a per-packet
// delay, then writes it back into the same device, from where the kernel forwards it on. The
// kernel here has no sch_netem and no NFQUEUE, so this is the userspace stand-in for
// `tc qdisc ... netem delay`. It sits on the router's forwarding path (policy routing sends the
// forwarded packets into the TUN), so the two hosts still talk to each other's own addresses: a
// relay at an address of its own would be routed around by DDS discovery, which learns and uses
// the peers' real locators.
//
// On SIGTERM or SIGINT it prints one JSON object to stdout and exits 0.
#include <fcntl.h>
#include <linux/if.h>
#include <linux/if_tun.h>
#include <poll.h>
#include <signal.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/ioctl.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <queue>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

struct Packet {
  Clock::time_point due;
  uint64_t seq = 0;      // arrival order over all packets: ties on `due` keep it
  uint64_t key = 0;      // direction (source and destination address)
  uint64_t key_seq = 0;  // arrival order within the direction, for counting reorders
  std::vector<uint8_t> bytes;
};

struct LaterFirst {
  bool operator()(const Packet& a, const Packet& b) const {
    return a.due != b.due ? a.due > b.due : a.seq > b.seq;
  }
};

// A link direction is the source/destination address pair: order is kept (or reordering counted)
// per direction, as on a real link, where the packets of one direction never wait for the other's.
uint64_t direction_of(const std::vector<uint8_t>& p) {
  if (p.size() >= 20 && (p[0] >> 4) == 4) {
    uint64_t key = 0;
    for (int i = 12; i < 20; ++i) key = (key << 8) | p[static_cast<size_t>(i)];
    return key;
  }
  if (p.size() >= 40 && (p[0] >> 4) == 6) {
    // IPv6 (link-local chatter): fold the addresses, a collision only merges two directions.
    uint64_t key = 6;
    for (int i = 8; i < 40; ++i) key = key * 1099511628211ULL + p[static_cast<size_t>(i)];
    return key;
  }
  return 0;
}

int open_tun(const std::string& name) {
  const int fd = open("/dev/net/tun", O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(std::string("open /dev/net/tun: ") + std::strerror(errno));
  ifreq ifr{};
  ifr.ifr_flags = IFF_TUN | IFF_NO_PI;
  std::snprintf(ifr.ifr_name, IFNAMSIZ, "%s", name.c_str());
  if (ioctl(fd, TUNSETIFF, &ifr) != 0) {
    const int err = errno;
    close(fd);
    throw std::runtime_error("TUNSETIFF " + name + ": " + std::strerror(err) +
                             " (create it first: ip tuntap add dev " + name + " mode tun)");
  }
  return fd;
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("vigor_link_delay"));

  CLI::App app{
      "vigor_link_delay: delays every packet routed into a TUN device by a uniform draw in "
      "[delay-jitter, delay+jitter] ms and writes it back. Prints a JSON summary on "
      "SIGTERM/SIGINT."};
  std::string tun;
  double delay_ms = 0;
  double jitter_ms = 0;
  unsigned seed = 1;
  bool reorder = false;
  long max_queue = 10000;
  std::string log_level = "info";
  app.add_option("--tun", tun, "TUN device to attach to (must exist)")->required();
  app.add_option("--delay-ms", delay_ms, "mean delay, ms (>= 0)");
  app.add_option("--jitter-ms", jitter_ms, "half-width of the uniform spread, ms (<= delay)");
  app.add_option("--seed", seed, "seed of the delay draws");
  app.add_flag("--reorder", reorder,
               "release every packet at its own draw (reorders); default: never before the "
               "previous packet of the same direction");
  app.add_option("--max-queue", max_queue, "packets held at most; beyond, dropped and counted");
  app.add_option("--log-level", log_level, "spdlog level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  const auto refuse = [](const std::string& why) {
    spdlog::error("{}", why);
    return 2;
  };
  if (!std::isfinite(delay_ms) || delay_ms < 0) return refuse("--delay-ms must be >= 0");
  if (!std::isfinite(jitter_ms) || jitter_ms < 0) return refuse("--jitter-ms must be >= 0");
  if (jitter_ms > delay_ms) {
    spdlog::error(
        "--jitter-ms ({}) must not exceed --delay-ms ({}): a packet cannot leave before "
        "it came",
        jitter_ms, delay_ms);
    return 2;
  }
  if (max_queue < 1) return refuse("--max-queue must be >= 1");
  if (tun.empty() || tun.size() >= IFNAMSIZ) return refuse("--tun: 1 to 15 characters");

  // Signals are taken through a descriptor so that the one poll() loop sees them.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  sigprocmask(SIG_BLOCK, &stop_signals, nullptr);
  const int sig_fd = signalfd(-1, &stop_signals, SFD_CLOEXEC | SFD_NONBLOCK);
  if (sig_fd < 0) {
    spdlog::error("signalfd: {}", std::strerror(errno));
    return 1;
  }

  int fd = -1;
  try {
    fd = open_tun(tun);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  spdlog::info("attached to {}: delay {} ms +- {} ms, {}, seed {}, queue {}", tun, delay_ms,
               jitter_ms, reorder ? "reordering" : "order kept", seed, max_queue);

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> draw(delay_ms - jitter_ms, delay_ms + jitter_ms);
  std::priority_queue<Packet, std::vector<Packet>, LaterFirst> queue;
  std::map<uint64_t, Clock::time_point> last_due;  // per direction, for keeping order
  std::map<uint64_t, uint64_t> arrived;            // per direction
  std::map<uint64_t, uint64_t> released_max;       // per direction: highest key_seq written + 1
  uint64_t packets = 0, dropped = 0, reordered = 0, write_errors = 0, seq = 0;
  size_t max_depth = 0;
  std::vector<uint8_t> buffer(65536);

  for (;;) {
    timespec wait{};
    timespec* timeout = nullptr;
    if (!queue.empty()) {
      const auto left = std::max(Clock::duration::zero(), queue.top().due - Clock::now());
      const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
      wait.tv_sec = static_cast<time_t>(ns / 1000000000);
      wait.tv_nsec = static_cast<long>(ns % 1000000000);
      timeout = &wait;
    }
    pollfd fds[2] = {{fd, POLLIN, 0}, {sig_fd, POLLIN, 0}};
    if (ppoll(fds, 2, timeout, nullptr) < 0 && errno != EINTR) {
      spdlog::error("ppoll: {}", std::strerror(errno));
      return 1;
    }
    if (fds[1].revents & POLLIN) break;
    if (fds[0].revents & POLLIN) {
      for (;;) {
        const ssize_t n = read(fd, buffer.data(), buffer.size());
        if (n < 0) {
          if (errno != EAGAIN && errno != EINTR) spdlog::warn("read: {}", std::strerror(errno));
          break;
        }
        const auto now = Clock::now();
        ++packets;
        if (queue.size() >= static_cast<size_t>(max_queue)) {
          ++dropped;
          continue;
        }
        Packet p;
        p.bytes.assign(buffer.begin(), buffer.begin() + n);
        p.key = direction_of(p.bytes);
        p.key_seq = arrived[p.key]++;
        p.seq = seq++;
        p.due = now + std::chrono::duration_cast<Clock::duration>(
                          std::chrono::duration<double, std::milli>(draw(rng)));
        if (!reorder) {
          auto& last = last_due[p.key];
          p.due = std::max(p.due, last);
          last = p.due;
        }
        queue.push(std::move(p));
        max_depth = std::max(max_depth, queue.size());
      }
    }
    const auto now = Clock::now();
    while (!queue.empty() && queue.top().due <= now) {
      const Packet& p = queue.top();
      auto& high = released_max[p.key];
      if (p.key_seq + 1 < high) {
        ++reordered;
      } else {
        high = p.key_seq + 1;
      }
      if (write(fd, p.bytes.data(), p.bytes.size()) < 0) ++write_errors;
      queue.pop();
    }
  }

  std::printf(
      "{\"packets\": %llu, \"dropped\": %llu, \"reordered\": %llu, \"max_queue\": %zu, "
      "\"queue_limit\": %ld, \"write_errors\": %llu, \"left_in_queue\": %zu}\n",
      static_cast<unsigned long long>(packets), static_cast<unsigned long long>(dropped),
      static_cast<unsigned long long>(reordered), max_depth, max_queue,
      static_cast<unsigned long long>(write_errors), queue.size());
  std::fflush(stdout);
  close(fd);
  close(sig_fd);
  return 0;
}
