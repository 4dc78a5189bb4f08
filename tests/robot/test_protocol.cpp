// The controller link's framing: round trips, every corruption refused with its reason,
// fragmented input, and random bytes that must never crash the decoder or yield a NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "vigor/controller_link/frame_decoder.hpp"
#include "vigor/controller_link/protocol.hpp"

namespace vigor::controller_link {
namespace {

State sample_state() {
  State s;
  s.cycle_index = 123456789012ULL;
  s.cycle_time_ns = 987654321098765ULL;
  s.status = ControllerStatus::kRunning;
  s.faults = fault::kSpeedClamped | fault::kJointLimit;
  s.command_echo = 41;
  s.position = {0.1, -0.2, 0.3, -0.4, 0.5, -0.6};
  s.velocity = {1e-3, -2e-3, 3e-3, -4e-3, 5e-3, -6e-3};
  s.turntable_angle = 0.0174533;
  return s;
}

Command sample_command() {
  Command c;
  c.state_sequence = 42;
  c.flags = command_flag::kRearm;
  c.velocity = {0.01, 0.02, -0.03, 0.04, -0.05, 0.06};
  return c;
}

Message decode_one(const std::vector<uint8_t>& bytes, std::string* error = nullptr) {
  FrameDecoder d;
  d.feed(bytes.data(), bytes.size());
  auto m = d.next();
  if (error) *error = d.error();
  if (!m) throw std::runtime_error("no message: " + d.error());
  return *m;
}

std::string refusal(const std::vector<uint8_t>& bytes) {
  FrameDecoder d;
  d.feed(bytes.data(), bytes.size());
  EXPECT_FALSE(d.next().has_value());
  EXPECT_TRUE(d.failed());
  return d.error();
}

void patch_crc(std::vector<uint8_t>& frame) {
  const uint32_t crc = crc32(frame.data(), frame.size() - kCrcSize);
  for (int i = 0; i < 4; ++i) frame[frame.size() - 4 + i] = static_cast<uint8_t>(crc >> (8 * i));
}

TEST(LinkProtocol, FrameSizesAreAsDocumented) {
  EXPECT_EQ(encode({1, Hello{}}).size(), 20u + 40u + 4u);
  EXPECT_EQ(encode({1, State{}}).size(), 20u + 136u + 4u);
  EXPECT_EQ(encode({1, Command{}}).size(), 20u + 64u + 4u);
  EXPECT_EQ(encode({1, TurntableRequest{}}).size(), 20u + 8u + 4u);
  const auto f = encode({7, Command{}});
  EXPECT_EQ(std::string(f.begin(), f.begin() + 4), "VGCL");
  EXPECT_EQ(f[4], 1);   // version, little-endian
  EXPECT_EQ(f[6], 3);   // type Command
  EXPECT_EQ(f[8], 64);  // payload length
  EXPECT_EQ(f[12], 7);  // sequence
}

TEST(LinkProtocol, CrcIsTheStandardCrc32) {
  const char* check = "123456789";  // the CRC-32 check value of the catalogue
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(check), 9), 0xCBF43926u);
}

TEST(LinkProtocol, RoundTripsEveryMessage) {
  Hello h{Role::kController, 6, 5, 4'000'000, "robot_sim rx90"};
  const Message mh = decode_one(encode({1, h}));
  const auto& h2 = std::get<Hello>(mh.payload);
  EXPECT_EQ(h2.role, Role::kController);
  EXPECT_EQ(h2.watchdog_cycles, 5);
  EXPECT_EQ(h2.cycle_period_ns, 4'000'000u);
  EXPECT_EQ(h2.name, "robot_sim rx90");

  const State s = sample_state();
  const Message ms = decode_one(encode({99, s}));
  EXPECT_EQ(ms.sequence, 99u);
  const auto& s2 = std::get<State>(ms.payload);
  EXPECT_EQ(s2.cycle_index, s.cycle_index);
  EXPECT_EQ(s2.cycle_time_ns, s.cycle_time_ns);
  EXPECT_EQ(s2.status, s.status);
  EXPECT_EQ(s2.faults, s.faults);
  EXPECT_EQ(s2.command_echo, s.command_echo);
  EXPECT_EQ(s2.position, s.position);
  EXPECT_EQ(s2.velocity, s.velocity);
  EXPECT_EQ(s2.turntable_angle, s.turntable_angle);

  const Command c = sample_command();
  const Message mc = decode_one(encode({3, c}));
  const auto& c2 = std::get<Command>(mc.payload);
  EXPECT_EQ(c2.state_sequence, 42u);
  EXPECT_EQ(c2.flags, command_flag::kRearm);
  EXPECT_EQ(c2.velocity, c.velocity);

  const Message mt = decode_one(encode({4, TurntableRequest{-1.5}}));
  const auto& t2 = std::get<TurntableRequest>(mt.payload);
  EXPECT_EQ(t2.angle, -1.5);
}

TEST(LinkProtocol, EncoderRefusesNonFiniteValues) {
  Command c = sample_command();
  c.velocity[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(encode({1, c}), ProtocolError);
  c.velocity[3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(encode({1, c}), ProtocolError);
  State s = sample_state();
  s.position[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(encode({1, s}), ProtocolError);
  EXPECT_THROW(encode({1, TurntableRequest{std::nan("")}}), ProtocolError);
  EXPECT_THROW(encode({1, Hello{Role::kGateway, 6, 0, 0, std::string(33, 'x')}}), ProtocolError);
  EXPECT_THROW(encode({1, Hello{Role::kGateway, 7, 0, 0, "g"}}), ProtocolError);
}

TEST(LinkProtocol, RefusesBadMagic) {
  auto f = encode({1, sample_command()});
  f[0] = 'X';
  EXPECT_NE(refusal(f).find("bad magic"), std::string::npos);
}

TEST(LinkProtocol, RefusesOtherVersion) {
  auto f = encode({1, sample_command()});
  f[4] = 2;
  patch_crc(f);
  EXPECT_NE(refusal(f).find("protocol version 2"), std::string::npos);
}

TEST(LinkProtocol, RefusesWrongLengthAtOnce) {
  auto f = encode({1, sample_command()});
  f[8] = 0xFF;  // 255-byte payload claimed for a Command
  f[9] = 0xFF;
  f.resize(kHeaderSize);  // the refusal must not wait for bytes that may never come
  EXPECT_NE(refusal(f).find("payload length"), std::string::npos);
}

TEST(LinkProtocol, RefusesUnknownType) {
  auto f = encode({1, sample_command()});
  f[6] = 77;
  patch_crc(f);
  EXPECT_NE(refusal(f).find("unknown message type 77"), std::string::npos);
}

TEST(LinkProtocol, RefusesCrcMismatch) {
  auto f = encode({1, sample_command()});
  f[kHeaderSize + 20] ^= 0x01;  // one bit of a velocity
  EXPECT_NE(refusal(f).find("CRC"), std::string::npos);
}

TEST(LinkProtocol, RefusesNanWithAValidCrc) {
  auto f = encode({1, sample_command()});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(&f[kHeaderSize + 16 + 8 * 2], &nan, 8);  // velocity[2] (host is little-endian)
  patch_crc(f);
  EXPECT_NE(refusal(f).find("Command.velocity[2] is not finite"), std::string::npos);
}

TEST(LinkProtocol, RefusesUnknownStatusAndRole) {
  auto f = encode({1, sample_state()});
  f[kHeaderSize + 16] = 9;  // status
  patch_crc(f);
  EXPECT_NE(refusal(f).find("State.status 9"), std::string::npos);
  auto h = encode({1, Hello{Role::kGateway, 6, 0, 0, "g"}});
  h[kHeaderSize] = 3;
  patch_crc(h);
  EXPECT_NE(refusal(h).find("Hello.role 3"), std::string::npos);
}

TEST(LinkProtocol, StaysFailedUntilReset) {
  auto bad = encode({1, sample_command()});
  bad[0] = 0;
  const auto good = encode({2, sample_command()});
  FrameDecoder d;
  d.feed(bad.data(), bad.size());
  d.feed(good.data(), good.size());
  EXPECT_FALSE(d.next().has_value());
  EXPECT_FALSE(d.next().has_value());  // nothing after a failure, even a good frame
  d.reset();
  d.feed(good.data(), good.size());
  EXPECT_TRUE(d.next().has_value());
}

TEST(LinkProtocol, DecodesByteByByte) {
  std::vector<uint8_t> stream;
  for (uint64_t seq = 1; seq <= 5; ++seq) {
    const auto f = seq % 2 ? encode({seq, sample_state()}) : encode({seq, sample_command()});
    stream.insert(stream.end(), f.begin(), f.end());
  }
  FrameDecoder d;
  std::vector<uint64_t> seen;
  for (uint8_t b : stream) {
    d.feed(&b, 1);
    while (auto m = d.next()) seen.push_back(m->sequence);
  }
  EXPECT_EQ(seen, (std::vector<uint64_t>{1, 2, 3, 4, 5}));
  EXPECT_EQ(d.buffered(), 0u);
  EXPECT_FALSE(d.failed());
}

TEST(LinkProtocol, DecodesRandomFragmentsAndCoalescedFrames) {
  std::mt19937 rng(3);
  std::vector<uint8_t> stream;
  const int frames = 2000;
  for (int i = 1; i <= frames; ++i) {
    const auto f = encode({static_cast<uint64_t>(i), sample_state()});
    stream.insert(stream.end(), f.begin(), f.end());
  }
  FrameDecoder d;
  uint64_t expected = 1;
  size_t pos = 0;
  std::uniform_int_distribution<size_t> chunk(1, 700);
  while (pos < stream.size()) {
    const size_t n = std::min(chunk(rng), stream.size() - pos);
    d.feed(stream.data() + pos, n);
    pos += n;
    while (auto m = d.next()) ASSERT_EQ(m->sequence, expected++);
  }
  EXPECT_EQ(expected, static_cast<uint64_t>(frames + 1));
  EXPECT_FALSE(d.failed());
}

bool has_non_finite(const Message& m) {
  if (const auto* c = std::get_if<Command>(&m.payload)) {
    for (double v : c->velocity) {
      if (!std::isfinite(v)) return true;
    }
  }
  if (const auto* s = std::get_if<State>(&m.payload)) {
    for (double v : s->position) {
      if (!std::isfinite(v)) return true;
    }
    for (double v : s->velocity) {
      if (!std::isfinite(v)) return true;
    }
  }
  return false;
}

TEST(LinkProtocol, RandomBytesNeverCrashNorYieldNan) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> byte(0, 255);
  int messages = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    FrameDecoder d;
    std::vector<uint8_t> junk(static_cast<size_t>(byte(rng)) + 1);
    for (auto& b : junk) b = static_cast<uint8_t>(byte(rng));
    if (trial % 2) std::memcpy(junk.data(), "VGCL\x01\x00", std::min<size_t>(6, junk.size()));
    d.feed(junk.data(), junk.size());
    while (auto m = d.next()) {
      ++messages;
      ASSERT_FALSE(has_non_finite(*m));
    }
  }
  // Mutated valid frames: one flipped byte is refused (by the CRC at least) every time.
  const auto good = encode({9, sample_command()});
  for (size_t i = 0; i < good.size(); ++i) {
    for (int bit = 0; bit < 8; ++bit) {
      auto f = good;
      f[i] ^= static_cast<uint8_t>(1u << bit);
      FrameDecoder d;
      d.feed(f.data(), f.size());
      const auto m = d.next();
      ASSERT_FALSE(m.has_value()) << "byte " << i << " bit " << bit;
    }
  }
  EXPECT_EQ(messages, 0) << "random bytes decoded into a message";
}

}  // namespace
}  // namespace vigor::controller_link
