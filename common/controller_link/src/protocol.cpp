#include "vigor/controller_link/protocol.hpp"

#include <zlib.h>

#include <cmath>

#include "wire.hpp"

namespace vigor::controller_link {

namespace wire {

constexpr size_t kNameSize = 32;

size_t payload_size(MessageType type) {
  switch (type) {
    case MessageType::kHello:
      return 1 + 1 + 2 + 4 + kNameSize;  // 40
    case MessageType::kState:
      return 8 + 8 + 4 + 4 + 8 + 6 * 8 * 2 + 8;  // 136
    case MessageType::kCommand:
      return 8 + 4 + 4 + 6 * 8;  // 64
    case MessageType::kTurntable:
      return 8;
  }
  return 0;
}

namespace {

void write(const Hello& h, Writer& w) {
  w.u8(static_cast<uint8_t>(h.role));
  w.u8(h.joint_count);
  w.u16(h.watchdog_cycles);
  w.u32(h.cycle_period_ns);
  char name[kNameSize] = {};
  h.name.copy(name, kNameSize);
  w.bytes(name, kNameSize);
}

void write(const State& s, Writer& w) {
  w.u64(s.cycle_index);
  w.u64(s.cycle_time_ns);
  w.u32(static_cast<uint32_t>(s.status));
  w.u32(s.faults);
  w.u64(s.command_echo);
  for (double v : s.position) w.f64(v);
  for (double v : s.velocity) w.f64(v);
  w.f64(s.turntable_angle);
}

void write(const Command& c, Writer& w) {
  w.u64(c.state_sequence);
  w.u32(c.flags);
  w.u32(0);  // reserved, keeps the velocities 8-byte aligned in the frame
  for (double v : c.velocity) w.f64(v);
}

void write(const TurntableRequest& t, Writer& w) { w.f64(t.angle); }

Hello read_hello(Reader& r) {
  Hello h;
  h.role = static_cast<Role>(r.u8());
  h.joint_count = r.u8();
  h.watchdog_cycles = r.u16();
  h.cycle_period_ns = r.u32();
  char name[kNameSize];
  r.bytes(name, kNameSize);
  size_t len = 0;
  while (len < kNameSize && name[len] != '\0') ++len;
  h.name.assign(name, len);
  return h;
}

State read_state(Reader& r) {
  State s;
  s.cycle_index = r.u64();
  s.cycle_time_ns = r.u64();
  s.status = static_cast<ControllerStatus>(r.u32());
  s.faults = r.u32();
  s.command_echo = r.u64();
  for (double& v : s.position) v = r.f64();
  for (double& v : s.velocity) v = r.f64();
  s.turntable_angle = r.f64();
  return s;
}

Command read_command(Reader& r) {
  Command c;
  c.state_sequence = r.u64();
  c.flags = r.u32();
  r.u32();  // reserved
  for (double& v : c.velocity) v = r.f64();
  return c;
}

}  // namespace

void write_payload(const Payload& payload, Writer& w) {
  std::visit([&w](const auto& p) { write(p, w); }, payload);
}

Payload read_payload(MessageType type, const uint8_t* data, size_t size) {
  const size_t expected = payload_size(type);
  if (expected == 0) {
    throw ProtocolError("unknown message type " + std::to_string(static_cast<unsigned>(type)));
  }
  if (size != expected) {
    throw ProtocolError(to_string(type) + " payload is " + std::to_string(size) +
                        " bytes, expected " + std::to_string(expected));
  }
  Reader r(data, size);
  Payload p;
  switch (type) {
    case MessageType::kHello:
      p = read_hello(r);
      break;
    case MessageType::kState:
      p = read_state(r);
      break;
    case MessageType::kCommand:
      p = read_command(r);
      break;
    case MessageType::kTurntable:
      p = TurntableRequest{r.f64()};
      break;
  }
  validate(p);
  return p;
}

}  // namespace wire

namespace {

// `what` is a literal: a std::string parameter would allocate on every frame validated (the
// gateway's real-time thread validates each Command it sends).
void require_finite(const JointArray& values, const char* what) {
  for (size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw ProtocolError(std::string(what) + "[" + std::to_string(i) + "] is not finite");
    }
  }
}

void check(const Hello& h) {
  if (h.role != Role::kController && h.role != Role::kGateway) {
    throw ProtocolError("Hello.role " + std::to_string(static_cast<unsigned>(h.role)) +
                        " is neither controller (1) nor gateway (2)");
  }
  if (h.joint_count != kJoints) {
    throw ProtocolError("Hello.joint_count is " + std::to_string(h.joint_count) + ", expected 6");
  }
  if (h.name.size() > wire::kNameSize) throw ProtocolError("Hello.name is longer than 32 bytes");
  for (char c : h.name) {
    if (c < 0x20 || c > 0x7e) throw ProtocolError("Hello.name has a non-printable byte");
  }
}

void check(const State& s) {
  if (static_cast<uint32_t>(s.status) > static_cast<uint32_t>(ControllerStatus::kFaulted)) {
    throw ProtocolError("State.status " + std::to_string(static_cast<uint32_t>(s.status)) +
                        " is not a known status");
  }
  require_finite(s.position, "State.position");
  require_finite(s.velocity, "State.velocity");
  if (!std::isfinite(s.turntable_angle)) throw ProtocolError("State.turntable_angle not finite");
}

void check(const Command& c) { require_finite(c.velocity, "Command.velocity"); }

void check(const TurntableRequest& t) {
  if (!std::isfinite(t.angle)) throw ProtocolError("Turntable.angle is not finite");
}

}  // namespace

void validate(const Payload& payload) {
  std::visit([](const auto& p) { check(p); }, payload);
}

MessageType type_of(const Payload& payload) {
  struct Visitor {
    MessageType operator()(const Hello&) const { return MessageType::kHello; }
    MessageType operator()(const State&) const { return MessageType::kState; }
    MessageType operator()(const Command&) const { return MessageType::kCommand; }
    MessageType operator()(const TurntableRequest&) const { return MessageType::kTurntable; }
  };
  return std::visit(Visitor{}, payload);
}

std::string to_string(MessageType type) {
  switch (type) {
    case MessageType::kHello:
      return "Hello";
    case MessageType::kState:
      return "State";
    case MessageType::kCommand:
      return "Command";
    case MessageType::kTurntable:
      return "Turntable";
  }
  return "type " + std::to_string(static_cast<unsigned>(type));
}

std::string to_string(ControllerStatus status) {
  switch (status) {
    case ControllerStatus::kWaiting:
      return "waiting";
    case ControllerStatus::kRunning:
      return "running";
    case ControllerStatus::kStopping:
      return "stopping";
    case ControllerStatus::kFaulted:
      return "faulted";
  }
  return "status " + std::to_string(static_cast<uint32_t>(status));
}

uint32_t crc32(const uint8_t* data, size_t size) {
  return static_cast<uint32_t>(::crc32(::crc32(0L, Z_NULL, 0), data, static_cast<uInt>(size)));
}

void encode_into(const Message& message, std::vector<uint8_t>& out) {
  validate(message.payload);
  const MessageType type = type_of(message.payload);
  const size_t start = out.size();
  out.reserve(start + kHeaderSize + wire::payload_size(type) + kCrcSize);
  wire::Writer w(out);
  w.u32(kMagic);
  w.u16(kVersion);
  w.u16(static_cast<uint16_t>(type));
  w.u32(static_cast<uint32_t>(wire::payload_size(type)));
  w.u64(message.sequence);
  wire::write_payload(message.payload, w);
  w.u32(crc32(out.data() + start, out.size() - start));
}

std::vector<uint8_t> encode(const Message& message) {
  std::vector<uint8_t> out;
  encode_into(message, out);
  return out;
}

}  // namespace vigor::controller_link
