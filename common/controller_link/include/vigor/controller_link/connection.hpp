#pragma once
// One end of the controller link: frames out (with this end's own sequence counter, from 1),
// messages in through the incremental decoder. Any error closes the connection and keeps the
// reason; the owner decides what a lost link means (both ends stop the arm).

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "vigor/controller_link/frame_decoder.hpp"
#include "vigor/controller_link/socket.hpp"

namespace vigor::controller_link {

class Connection {
 public:
  Connection() = default;
  Connection(Socket socket, std::string peer);

  bool open() const { return socket_.valid(); }
  const std::string& peer() const { return peer_; }
  // Why the connection closed ("" while open).
  const std::string& error() const { return error_; }
  void close(const std::string& reason);

  // Encodes and sends; returns the sequence used, or 0 when the connection is (now) closed.
  // The frame is queued if the socket is full; more than `max_backlog` bytes queued means the
  // peer stopped reading, and the connection is closed.
  uint64_t send(const Payload& payload);

  // Whatever whole messages have arrived, waiting up to `timeout` for the first bytes. The
  // list is this connection's and is valid until the next call (it keeps its capacity, so a
  // steady stream is received without allocating).
  const std::vector<Message>& receive(std::chrono::milliseconds timeout);

  uint64_t last_sent_sequence() const { return sequence_; }
  size_t backlog() const { return out_.size(); }
  static constexpr size_t kMaxBacklog = 64 * 1024;

 private:
  bool flush();
  Socket socket_;
  std::string peer_;
  std::string error_;
  FrameDecoder decoder_;
  std::vector<uint8_t> out_;
  std::vector<Message> received_;
  uint64_t sequence_ = 0;
};

}  // namespace vigor::controller_link
