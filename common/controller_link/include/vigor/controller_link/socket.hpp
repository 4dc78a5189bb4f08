#pragma once
// Minimal RAII TCP for the controller link: non-blocking sockets with TCP_NODELAY (one small
// frame per cycle must not wait for Nagle). Errors throw std::runtime_error naming the address.

#include <chrono>
#include <cstdint>
#include <string>

namespace vigor::controller_link {

class Socket {
 public:
  Socket() = default;
  explicit Socket(int fd) : fd_(fd) {}
  ~Socket() { close(); }
  Socket(Socket&& other) noexcept : fd_(other.release()) {}
  Socket& operator=(Socket&& other) noexcept;
  Socket(const Socket&) = delete;
  Socket& operator=(const Socket&) = delete;

  int fd() const { return fd_; }
  bool valid() const { return fd_ >= 0; }
  void close();
  int release();

 private:
  int fd_ = -1;
};

// Listens on address:port (port 0 picks a free one; read it with bound_port).
Socket listen_tcp(const std::string& address, uint16_t port);
uint16_t bound_port(const Socket& socket);
// The next pending connection, waiting up to `timeout`; an invalid Socket when none came.
Socket accept_tcp(const Socket& listener, std::chrono::milliseconds timeout,
                  std::string* peer = nullptr);
// Connects within `timeout`; throws when refused, unreachable or too slow.
Socket connect_tcp(const std::string& host, uint16_t port, std::chrono::milliseconds timeout);

}  // namespace vigor::controller_link
