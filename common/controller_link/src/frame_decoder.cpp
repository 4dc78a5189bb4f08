#include "vigor/controller_link/frame_decoder.hpp"

#include <cstdio>

#include "wire.hpp"

namespace vigor::controller_link {

namespace {
std::string hex32(uint32_t v) {
  char s[16];
  std::snprintf(s, sizeof s, "0x%08X", v);
  return s;
}
}  // namespace

void FrameDecoder::feed(const uint8_t* data, size_t size) {
  if (failed() || size == 0) return;
  // Compact once the consumed prefix dominates, so a long-lived stream does not grow the buffer.
  if (consumed_ > 4096 && consumed_ * 2 > buffer_.size()) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(consumed_));
    consumed_ = 0;
  }
  buffer_.insert(buffer_.end(), data, data + size);
}

std::optional<Message> FrameDecoder::fail(std::string reason) {
  error_ = std::move(reason);
  buffer_.clear();
  consumed_ = 0;
  return std::nullopt;
}

std::optional<Message> FrameDecoder::next() {
  if (failed() || buffered() < kHeaderSize) return std::nullopt;
  const uint8_t* frame = buffer_.data() + consumed_;
  wire::Reader header(frame, kHeaderSize);
  const uint32_t magic = header.u32();
  const uint16_t version = header.u16();
  const uint16_t type = header.u16();
  const uint32_t length = header.u32();
  const uint64_t sequence = header.u64();
  // Refuse a bad header at once rather than wait for `length` bytes that may never come.
  if (magic != kMagic) {
    return fail("bad magic " + hex32(magic) + ", expected " + hex32(kMagic) + " ('VGCL')");
  }
  if (version != kVersion) {
    return fail("protocol version " + std::to_string(version) +
                " is not supported (this end speaks " + std::to_string(kVersion) + ")");
  }
  const auto message_type = static_cast<MessageType>(type);
  const size_t expected = wire::payload_size(message_type);
  if (expected == 0) return fail("unknown message type " + std::to_string(type));
  if (length != expected) {
    return fail(to_string(message_type) + " with payload length " + std::to_string(length) +
                ", expected " + std::to_string(expected));
  }
  if (buffered() < kHeaderSize + length + kCrcSize) return std::nullopt;
  wire::Reader tail(frame + kHeaderSize + length, kCrcSize);
  const uint32_t crc = tail.u32();
  const uint32_t computed = crc32(frame, kHeaderSize + length);
  if (crc != computed) {
    return fail(to_string(message_type) + " sequence " + std::to_string(sequence) + ": CRC " +
                hex32(crc) + " does not match the computed " + hex32(computed));
  }
  Message message;
  message.sequence = sequence;
  try {
    message.payload = wire::read_payload(message_type, frame + kHeaderSize, length);
  } catch (const ProtocolError& e) {
    return fail(to_string(message_type) + " sequence " + std::to_string(sequence) + ": " +
                e.what());
  }
  consumed_ += kHeaderSize + length + kCrcSize;
  if (consumed_ == buffer_.size()) {
    buffer_.clear();
    consumed_ = 0;
  }
  return message;
}

void FrameDecoder::reset() {
  buffer_.clear();
  consumed_ = 0;
  error_.clear();
}

}  // namespace vigor::controller_link
