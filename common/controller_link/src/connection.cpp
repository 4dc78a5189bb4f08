#include "vigor/controller_link/connection.hpp"

#include <poll.h>
#include <sys/socket.h>

#include <cerrno>
#include <cstring>

namespace vigor::controller_link {

Connection::Connection(Socket socket, std::string peer)
    : socket_(std::move(socket)), peer_(std::move(peer)) {}

void Connection::close(const std::string& reason) {
  if (!socket_.valid()) return;
  error_ = reason;
  socket_.close();
  out_.clear();
}

bool Connection::flush() {
  while (!out_.empty() && socket_.valid()) {
    const ssize_t n = ::send(socket_.fd(), out_.data(), out_.size(), MSG_NOSIGNAL);
    if (n > 0) {
      out_.erase(out_.begin(), out_.begin() + n);
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
    if (n < 0 && errno == EINTR) continue;
    close(std::string("send failed: ") + std::strerror(errno));
    return false;
  }
  if (out_.size() > kMaxBacklog) {
    close("peer is not reading (" + std::to_string(out_.size()) + " bytes queued)");
    return false;
  }
  return socket_.valid();
}

uint64_t Connection::send(const Payload& payload) {
  if (!socket_.valid()) return 0;
  Message m{sequence_ + 1, payload};
  encode_into(m, out_);  // throws on a non-finite value: nothing queued, never sent
  sequence_ = m.sequence;
  return flush() ? m.sequence : 0;
}

const std::vector<Message>& Connection::receive(std::chrono::milliseconds timeout) {
  std::vector<Message>& messages = received_;
  messages.clear();
  if (!socket_.valid()) return messages;
  flush();
  pollfd p{socket_.fd(), POLLIN, 0};
  const int ready = ::poll(&p, 1, static_cast<int>(timeout.count()));
  if (ready < 0 && errno != EINTR) {
    close(std::string("poll failed: ") + std::strerror(errno));
    return messages;
  }
  uint8_t chunk[4096];
  while (socket_.valid()) {
    const ssize_t n = ::recv(socket_.fd(), chunk, sizeof chunk, 0);
    if (n > 0) {
      decoder_.feed(chunk, static_cast<size_t>(n));
      continue;
    }
    if (n == 0) {
      close("peer closed the connection");
    } else if (errno == EINTR) {
      continue;
    } else if (errno != EAGAIN && errno != EWOULDBLOCK) {
      close(std::string("recv failed: ") + std::strerror(errno));
    }
    break;
  }
  // Messages that arrived whole before a close are still delivered.
  while (auto m = decoder_.next()) messages.push_back(std::move(*m));
  if (decoder_.failed()) close("protocol error: " + decoder_.error());
  return messages;
}

}  // namespace vigor::controller_link
