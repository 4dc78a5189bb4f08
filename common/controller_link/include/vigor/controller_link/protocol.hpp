#pragma once
// Messages of the controller link, protocol version 1 (docs/controller-protocol.md).
//
// Frame: header (20 bytes) | payload (payload_length bytes) | CRC32 (4 bytes), little-endian:
//   magic u32 "VGCL" | version u16 | type u16 | payload_length u32 | sequence u64
// The CRC32 (IEEE 802.3, as zlib's crc32) covers the header and the payload.
//
// The controller sends one State per control cycle; the gateway answers each with one Command
// whose state_sequence echoes that State's header sequence (as KUKA RSI echoes IPOC).

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace vigor::controller_link {

constexpr uint32_t kMagic = 0x4C434756;  // bytes 'V' 'G' 'C' 'L' on the wire
constexpr uint16_t kVersion = 1;
constexpr size_t kHeaderSize = 20;
constexpr size_t kCrcSize = 4;
constexpr size_t kMaxPayload = 1024;
constexpr int kJoints = 6;

using JointArray = std::array<double, kJoints>;

enum class MessageType : uint16_t {
  kHello = 1,      // both directions, once after connecting
  kState = 2,      // controller -> gateway, every cycle
  kCommand = 3,    // gateway -> controller, one per State
  kTurntable = 4,  // gateway -> controller: step the turntable (simulator) to an angle
};

enum class Role : uint8_t { kController = 1, kGateway = 2 };

// What the controller is doing this cycle.
enum class ControllerStatus : uint32_t {
  kWaiting = 0,   // no command stream yet (after start): at rest, ready
  kRunning = 1,   // commands are being applied
  kStopping = 2,  // its watchdog fired: decelerating to rest on its own
  kFaulted = 3,   // at rest after a stop, commands ignored until a re-arm (see Command flags)
};

// Bits of State::faults. kWatchdog is latched with kFaulted; the limit bits report this cycle.
namespace fault {
constexpr uint32_t kWatchdog = 1u << 0;       // N missed or late commands in a row
constexpr uint32_t kJointLimit = 1u << 1;     // a joint is held at its position limit
constexpr uint32_t kSpeedClamped = 1u << 2;   // the command exceeded a joint speed limit
constexpr uint32_t kAccelClamped = 1u << 3;   // the command exceeded the acceleration limit
constexpr uint32_t kClientLost = 1u << 4;     // the connection dropped while running
constexpr uint32_t kProtocolError = 1u << 5;  // the client sent a frame the decoder refused
}  // namespace fault

// Bits of Command::flags.
namespace command_flag {
// Ask a kFaulted controller to return to kRunning. Honoured only with all velocities zero, the
// arm at rest, and after enough consecutive on-time commands (a fresh stream), see the doc.
constexpr uint32_t kRearm = 1u << 0;
}  // namespace command_flag

struct Hello {
  Role role = Role::kGateway;
  uint8_t joint_count = kJoints;
  uint16_t watchdog_cycles = 0;  // controller: N of its watchdog; gateway: 0
  uint32_t cycle_period_ns = 0;  // controller: its cycle; gateway: 0
  std::string name;              // at most 32 bytes, printable ASCII
};

struct State {
  uint64_t cycle_index = 0;    // counts cycles since the controller started
  uint64_t cycle_time_ns = 0;  // start of this cycle, controller's monotonic clock
  ControllerStatus status = ControllerStatus::kWaiting;
  uint32_t faults = 0;         // fault:: bits
  uint64_t command_echo = 0;   // state sequence echoed by the command applied this cycle, 0 none
  JointArray position{};       // rad (measured: encoder noise included)
  JointArray velocity{};       // rad/s
  double turntable_angle = 0;  // rad
};

struct Command {
  uint64_t state_sequence = 0;  // header sequence of the State this answers
  uint32_t flags = 0;           // command_flag:: bits
  JointArray velocity{};        // rad/s, finite
};

struct TurntableRequest {
  double angle = 0;  // rad, finite
};

using Payload = std::variant<Hello, State, Command, TurntableRequest>;

struct Message {
  uint64_t sequence = 0;  // the sender's own counter, +1 per frame
  Payload payload;
};

class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

MessageType type_of(const Payload& payload);
std::string to_string(MessageType type);
std::string to_string(ControllerStatus status);

// The whole frame. Throws ProtocolError if a value is not representable (a non-finite number,
// a name too long or not printable): a bad command never leaves the sender.
std::vector<uint8_t> encode(const Message& message);
// The same frame appended to `out` (nothing is appended if it throws): with a buffer that keeps
// its capacity, sending allocates nothing (the gateway's real-time thread).
void encode_into(const Message& message, std::vector<uint8_t>& out);

// Payload validation shared by the decoder; throws ProtocolError naming the field.
void validate(const Payload& payload);

// CRC-32 (IEEE 802.3 polynomial, reflected, as zlib's crc32 and Ethernet) of a byte range.
uint32_t crc32(const uint8_t* data, size_t size);

}  // namespace vigor::controller_link
