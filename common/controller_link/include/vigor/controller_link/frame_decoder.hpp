#pragma once
// Incremental decoder: feed it whatever recv() returned (any fragmentation), take whole messages.
// A bad frame (magic, version, length, type, CRC, or a payload field such as a NaN velocity)
// puts the decoder in a failed state with the reason; a byte stream cannot be trusted after
// that, so the owner drops the connection. Nothing is ever produced from a frame that failed.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vigor/controller_link/protocol.hpp"

namespace vigor::controller_link {

class FrameDecoder {
 public:
  void feed(const uint8_t* data, size_t size);

  // The next whole message, or nothing when more bytes are needed or the decoder has failed.
  std::optional<Message> next();

  bool failed() const { return !error_.empty(); }
  const std::string& error() const { return error_; }
  size_t buffered() const { return buffer_.size() - consumed_; }
  void reset();

 private:
  std::optional<Message> fail(std::string reason);
  std::vector<uint8_t> buffer_;
  size_t consumed_ = 0;
  std::string error_;
};

}  // namespace vigor::controller_link
