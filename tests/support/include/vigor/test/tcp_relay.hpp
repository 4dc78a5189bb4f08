#pragma once
// A TCP relay the test owns, between the gateway and the controller. pause() cuts the link
// silently: nothing is forwarded, read, closed or reset until resume(), as when a cable is
// pulled (no FIN, no RST reaches either end).

#include <poll.h>
#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "vigor/controller_link/socket.hpp"

namespace vigor::testing {

class TcpRelay {
 public:
  explicit TcpRelay(uint16_t upstream_port)
      : upstream_port_(upstream_port),
        listener_(controller_link::listen_tcp("127.0.0.1", 0)),
        thread_([this] { run(); }) {}
  ~TcpRelay() {
    stop_ = true;
    thread_.join();
  }
  uint16_t port() const { return controller_link::bound_port(listener_); }
  void pause() { paused_ = true; }
  void resume() { paused_ = false; }

 private:
  struct Pair {
    controller_link::Socket down, up;
  };

  static bool forward(int from, int to) {
    char buf[4096];
    const ssize_t n = ::recv(from, buf, sizeof buf, 0);
    if (n == 0) return false;
    if (n < 0) return errno == EAGAIN || errno == EWOULDBLOCK;
    ssize_t sent = 0;
    while (sent < n) {
      const ssize_t m = ::send(to, buf + sent, static_cast<size_t>(n - sent), MSG_NOSIGNAL);
      if (m < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        std::this_thread::sleep_for(std::chrono::microseconds(100));
        continue;
      }
      if (m <= 0) return false;
      sent += m;
    }
    return true;
  }

  void run() {
    std::vector<Pair> pairs;
    while (!stop_) {
      if (paused_) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      controller_link::Socket down = controller_link::accept_tcp(listener_, std::chrono::milliseconds(0));
      if (down.valid()) {
        try {
          controller_link::Socket up =
              controller_link::connect_tcp("127.0.0.1", upstream_port_, std::chrono::milliseconds(500));
          pairs.push_back({std::move(down), std::move(up)});
        } catch (const std::exception&) {
          // upstream not there: drop the client
        }
      }
      std::vector<pollfd> fds;
      for (auto& p : pairs) {
        fds.push_back({p.down.fd(), POLLIN, 0});
        fds.push_back({p.up.fd(), POLLIN, 0});
      }
      if (fds.empty()) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      ::poll(fds.data(), fds.size(), 1);
      if (paused_) continue;
      for (size_t i = 0; i < pairs.size(); ++i) {
        bool ok = true;
        if (fds[2 * i].revents) ok = forward(pairs[i].down.fd(), pairs[i].up.fd()) && ok;
        if (fds[2 * i + 1].revents) ok = forward(pairs[i].up.fd(), pairs[i].down.fd()) && ok;
        if (!ok) {
          pairs[i].down.close();
          pairs[i].up.close();
        }
      }
      std::erase_if(pairs, [](const Pair& p) { return !p.down.valid(); });
    }
  }

  uint16_t upstream_port_;
  controller_link::Socket listener_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> paused_{false};
  std::thread thread_;
};

}  // namespace vigor::testing
