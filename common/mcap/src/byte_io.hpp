#pragma once
// Little-endian encoding and bounds-checked decoding of MCAP primitive types (internal).

#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <vigor/mcap/errors.hpp>
#include <vigor/mcap/records.hpp>

namespace vigor::mcap::detail {

// Appends to a byte vector.
class ByteWriter {
 public:
  explicit ByteWriter(Bytes& out) : out_(out) {}

  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { little_endian(v, 2); }
  void u32(std::uint32_t v) { little_endian(v, 4); }
  void u64(std::uint64_t v) { little_endian(v, 8); }
  void raw(ByteView bytes) { out_.insert(out_.end(), bytes.begin(), bytes.end()); }
  void string(std::string_view s) {
    u32(static_cast<std::uint32_t>(s.size()));
    out_.insert(out_.end(), s.begin(), s.end());
  }
  void string_map(const KeyValueMap& map);
  void u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& map);

  // Writes a record prefix with a placeholder length; finish_record() fills it in.
  std::size_t begin_record(Opcode opcode) {
    u8(static_cast<std::uint8_t>(opcode));
    const std::size_t length_at = out_.size();
    u64(0);
    return length_at;
  }
  void finish_record(std::size_t length_at) {
    const std::uint64_t length = out_.size() - length_at - 8;
    for (int i = 0; i < 8; ++i) out_[length_at + i] = static_cast<std::uint8_t>(length >> (8 * i));
  }
  std::size_t size() const { return out_.size(); }

 private:
  void little_endian(std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  Bytes& out_;
};

// Reads from a byte span; every read past the end throws McapError naming `what` (the record)
// and the absolute file offset.
class ByteReader {
 public:
  ByteReader(ByteView bytes, std::uint64_t base_offset, const char* what)
      : bytes_(bytes), base_(base_offset), what_(what) {}

  std::uint8_t u8() { return static_cast<std::uint8_t>(take(1)[0]); }
  std::uint16_t u16() { return static_cast<std::uint16_t>(little_endian(2)); }
  std::uint32_t u32() { return static_cast<std::uint32_t>(little_endian(4)); }
  std::uint64_t u64() { return little_endian(8); }
  std::string string() {
    const std::uint32_t n = u32();
    ByteView s = take(n);
    return std::string(reinterpret_cast<const char*>(s.data()), s.size());
  }
  ByteView bytes(std::uint64_t n) { return take(n); }
  ByteView u32_prefixed_bytes() { return take(u32()); }
  ByteView u64_prefixed_bytes() { return take(u64()); }
  KeyValueMap string_map();
  std::map<std::uint16_t, std::uint64_t> u16_u64_map();
  std::size_t remaining() const { return bytes_.size() - position_; }
  std::uint64_t offset() const { return base_ + position_; }

 private:
  ByteView take(std::uint64_t n) {
    if (n > remaining()) {
      throw McapError(std::string(what_) + " at offset " + std::to_string(offset()) +
                      ": field needs " + std::to_string(n) + " bytes, record has " +
                      std::to_string(remaining()) + " left");
    }
    ByteView out = bytes_.subspan(position_, n);
    position_ += n;
    return out;
  }
  std::uint64_t little_endian(int n) {
    ByteView b = take(n);
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(b[i]) << (8 * i);
    return v;
  }

  ByteView bytes_;
  std::uint64_t base_;
  const char* what_;
  std::size_t position_ = 0;
};

inline std::uint64_t load_u64(const std::uint8_t* p) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace vigor::mcap::detail
