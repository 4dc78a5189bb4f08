#pragma once
// Recordings with known content for the vigor plot tests: samples of the generated types,
// serialized by their Fast DDS type support (the bytes a DataWriter sends, which vigor record
// stores), written with the project's MCAP writer, with the schemas vigor record uses.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>
#include <vigor/mcap/writer.hpp>
#include <vigor_msgs/idl_schemas.hpp>

#include "vigor/runtime/msg_types.hpp"

namespace vigor::plot_tool::test {

// Log time of the first message: every time below is relative to it.
inline constexpr std::uint64_t kStartNs = 1'700'000'000'000'000'000ull;

inline std::int64_t at(double t_s) {
  return static_cast<std::int64_t>(kStartNs) + static_cast<std::int64_t>(t_s * 1e9);
}

template <class Msg>
std::vector<std::uint8_t> serialize(const Msg& msg) {
  typename runtime::TypeSupportOf<Msg>::type support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      support.getSerializedSizeProvider(const_cast<Msg*>(&msg))());
  if (!support.serialize(const_cast<Msg*>(&msg), &payload)) throw std::runtime_error("serialize");
  return {payload.data, payload.data + payload.length};
}

class SyntheticRecording {
 public:
  explicit SyntheticRecording(const std::filesystem::path& file) : writer_(file, options()) {}

  // Writes `msg` on `topic` (type `type_name`) with log time `t_s` after the start.
  template <class Msg>
  void write(const std::string& topic, const std::string& type_name, double t_s, const Msg& msg) {
    auto channel = channels_.find(topic);
    if (channel == channels_.end()) {
      const auto schema = writer_.add_schema(type_name, "omgidl", msg::idl_schemas().at(type_name));
      channel = channels_.emplace(topic, writer_.add_channel(topic, "cdr", schema)).first;
    }
    const auto data = serialize(msg);
    writer_.write(mcap::Message{channel->second, sequence_++, static_cast<std::uint64_t>(at(t_s)),
                                static_cast<std::uint64_t>(at(t_s)), data});
  }
  void close() { writer_.close(); }

 private:
  static mcap::WriterOptions options() {
    mcap::WriterOptions o;
    o.sync_on_chunk_close = false;
    o.chunk_size = 64 * 1024;  // several chunks
    return o;
  }
  mcap::McapWriter writer_;
  std::map<std::string, std::uint16_t> channels_;
  std::uint32_t sequence_ = 0;
};

}  // namespace vigor::plot_tool::test
