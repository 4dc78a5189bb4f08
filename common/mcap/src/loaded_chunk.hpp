#pragma once
// Internals shared by the reader's source files.

#include <cstdint>
#include <cstdio>
#include <string>
#include <vigor/mcap/reader.hpp>

#include "record_codec.hpp"

namespace vigor::mcap {

struct MessageCursor::Loaded {
  Bytes owned;
  ByteView records;               // `owned`, or a view into the mapped file (uncompressed chunk)
  std::uint64_t file_offset = 0;  // of the chunk (or loose message) record, for messages
};

namespace detail {

inline constexpr std::uint64_t kFooterRecordSize = kRecordPrefixSize + kFooterContentSize;

inline std::string hex32(std::uint32_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%08x", v);
  return text;
}

}  // namespace detail
}  // namespace vigor::mcap
