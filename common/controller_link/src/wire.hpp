#pragma once
// Little-endian field writers and readers, and the payload codec used by encode() and the
// decoder. Private to the library.

#include <bit>
#include <cstdint>
#include <cstring>
#include <vector>

#include "vigor/controller_link/protocol.hpp"

namespace vigor::controller_link::wire {

class Writer {
 public:
  explicit Writer(std::vector<uint8_t>& out) : out_(out) {}
  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { put(v, 2); }
  void u32(uint32_t v) { put(v, 4); }
  void u64(uint64_t v) { put(v, 8); }
  void f64(double v) { u64(std::bit_cast<uint64_t>(v)); }
  void bytes(const void* p, size_t n) {
    const auto* b = static_cast<const uint8_t*>(p);
    out_.insert(out_.end(), b, b + n);
  }

 private:
  void put(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t>& out_;
};

class Reader {
 public:
  Reader(const uint8_t* p, size_t n) : p_(p), n_(n) {}
  uint8_t u8() { return static_cast<uint8_t>(get(1)); }
  uint16_t u16() { return static_cast<uint16_t>(get(2)); }
  uint32_t u32() { return static_cast<uint32_t>(get(4)); }
  uint64_t u64() { return get(8); }
  double f64() { return std::bit_cast<double>(u64()); }
  void bytes(void* out, size_t n) {
    need(n);
    std::memcpy(out, p_ + pos_, n);
    pos_ += n;
  }
  size_t remaining() const { return n_ - pos_; }

 private:
  void need(size_t n) const {
    if (pos_ + n > n_) throw ProtocolError("payload shorter than its fields");
  }
  uint64_t get(int n) {
    need(static_cast<size_t>(n));
    uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<uint64_t>(p_[pos_ + i]) << (8 * i);
    pos_ += static_cast<size_t>(n);
    return v;
  }
  const uint8_t* p_;
  size_t n_;
  size_t pos_ = 0;
};

// Exact payload size of each type (the decoder refuses any other length).
size_t payload_size(MessageType type);
void write_payload(const Payload& payload, Writer& w);
// Throws ProtocolError (unknown type, wrong length, bad field).
Payload read_payload(MessageType type, const uint8_t* data, size_t size);

}  // namespace vigor::controller_link::wire
