#pragma once
// Helpers shared by the MCAP tests: a scratch directory, a deterministic message set and a
// minimal hand-written CDR (XCDR1, little-endian) serializer.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>
#include <vigor/mcap/reader.hpp>
#include <vigor/mcap/writer.hpp>

namespace vigor::mcap::test {

// A fresh directory per test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "vigor_mcap_" + std::string(info->test_suite_name()) + "_" + info->name() +
                       "_" + std::to_string(::getpid());
    std::replace(name.begin(), name.end(), '/', '_');  // parameterized names hold slashes
    path_ = std::filesystem::temp_directory_path() / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

inline std::vector<std::uint8_t> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void write_file(const std::filesystem::path& path, const std::uint8_t* data,
                       std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
}

// The payload of message `i` on `channel`: its size and bytes depend on both, so any mix-up
// or corruption is visible.
inline std::vector<std::uint8_t> payload(std::uint16_t channel, std::uint32_t i) {
  std::vector<std::uint8_t> data(16 + (i * 37 + channel * 11) % 700);
  for (std::size_t k = 0; k < data.size(); ++k) {
    data[k] = static_cast<std::uint8_t>((k * 7 + i * 13 + channel * 101) & 0xFF);
  }
  std::memcpy(data.data(), &i, 4);
  std::memcpy(data.data() + 4, &channel, 2);
  return data;
}

struct Written {
  std::uint16_t channel_id;
  std::uint32_t sequence;
  Timestamp log_time;
  Timestamp publish_time;
  std::vector<std::uint8_t> data;
};

inline std::vector<Written> read_all(McapReader& reader, MessageFilter filter = {}) {
  std::vector<Written> out;
  auto cursor = reader.messages(std::move(filter));
  while (const auto view = cursor.next()) {
    out.push_back({view->message.channel_id,
                   view->message.sequence,
                   view->message.log_time,
                   view->message.publish_time,
                   {view->message.data.begin(), view->message.data.end()}});
  }
  return out;
}

inline bool same(const Written& a, const Written& b) {
  return a.channel_id == b.channel_id && a.sequence == b.sequence && a.log_time == b.log_time &&
         a.publish_time == b.publish_time && a.data == b.data;
}

inline constexpr const char* kSampleIdl = R"(module vigor {
  module test {
    struct Point {
      double x;
      double y;
      double z;
    };
    struct Sample {
      uint32 seq;
      string label;
      double value;
      Point position;
      sequence<uint8> payload;
      int16 small;
    };
  };
};
)";

// XCDR1 little-endian ("CDR_LE", encapsulation 00 01 00 00); alignment is relative to the
// byte after the 4-byte encapsulation header, 8 at most.
class CdrWriter {
 public:
  CdrWriter() : bytes_{0x00, 0x01, 0x00, 0x00} {}
  void u8(std::uint8_t v) { put(&v, 1, 1); }
  void i16(std::int16_t v) { put(&v, 2, 2); }
  void u32(std::uint32_t v) { put(&v, 4, 4); }
  void f64(double v) { put(&v, 8, 8); }
  void string(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size() + 1));  // length includes the terminating NUL
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    bytes_.push_back(0);
  }
  void octets(const std::vector<std::uint8_t>& v) {
    u32(static_cast<std::uint32_t>(v.size()));
    bytes_.insert(bytes_.end(), v.begin(), v.end());
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  void put(const void* p, std::size_t size, std::size_t alignment) {
    while ((bytes_.size() - 4) % alignment != 0) bytes_.push_back(0);
    const auto* b = static_cast<const std::uint8_t*>(p);
    bytes_.insert(bytes_.end(), b, b + size);  // host is little-endian (x86-64, aarch64)
  }
  std::vector<std::uint8_t> bytes_;
};

struct SampleValues {
  std::uint32_t seq;
  std::string label;
  double value;
  double x, y, z;
  std::vector<std::uint8_t> payload;
  std::int16_t small;
};

inline std::vector<std::uint8_t> serialize_sample(const SampleValues& s) {
  CdrWriter w;
  w.u32(s.seq);
  w.string(s.label);
  w.f64(s.value);
  w.f64(s.x);
  w.f64(s.y);
  w.f64(s.z);
  w.octets(s.payload);
  w.i16(s.small);
  return w.bytes();
}

}  // namespace vigor::mcap::test
