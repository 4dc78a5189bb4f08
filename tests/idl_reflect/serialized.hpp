#pragma once
// Payloads serialized by the real generated type support (what Fast DDS puts on the wire), and
// the JSON every field of the round-trip samples must decode to.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cstring>
#include <string>
#include <vector>

#include "roundtrip_types.hpp"
#include "vigor/idl_reflect/decode.hpp"

namespace vigor::test {

using Bytes = std::vector<uint8_t>;
using vigor::idl_reflect::Json;

// Little endian through the PubSubType, exactly as a DataWriter serializes.
template <class Msg>
Bytes serialize(const Msg& msg) {
  typename vigor::runtime::TypeSupportOf<Msg>::type support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      support.getSerializedSizeProvider(const_cast<Msg*>(&msg))());
  if (!support.serialize(const_cast<Msg*>(&msg), &payload)) throw std::runtime_error("serialize");
  return Bytes(payload.data, payload.data + payload.length);
}

// Big endian through Fast CDR directly (Fast DDS never writes it on this host, others may).
template <class Msg>
Bytes serialize_big_endian(const Msg& msg) {
  Bytes buffer(Msg::getCdrSerializedSize(msg) + 8);
  eprosima::fastcdr::FastBuffer fast(reinterpret_cast<char*>(buffer.data()), buffer.size());
  eprosima::fastcdr::Cdr ser(fast, eprosima::fastcdr::Cdr::BIG_ENDIANNESS,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  ser.serialize_encapsulation();
  msg.serialize(ser);
  buffer.resize(ser.getSerializedDataLength());
  return buffer;
}

template <size_t N>
std::string c_string(const std::array<char, N>& chars) {
  return std::string(chars.data(), strnlen(chars.data(), N));
}

template <class Container>
Json array_of(const Container& c) {
  Json a = Json::array();
  for (const auto& v : c) a.push_back(v);
  return a;
}

inline Json octets(const std::vector<uint8_t>& bytes, size_t head = 16) {
  Json h = Json::array();
  for (size_t i = 0; i < std::min(head, bytes.size()); ++i) h.push_back(bytes[i]);
  return Json{{"length", bytes.size()}, {"head", h}};
}

inline Json expected(const vigor::msg::Header& h) {
  return Json{{"stamp_ns", h.stamp_ns()}, {"frame_id", h.frame_id()}, {"seq", h.seq()}};
}

inline Json expected(const vigor::msg::Image& m) {
  return Json{{"header", expected(m.header())},
              {"height", m.height()},
              {"width", m.width()},
              {"encoding", m.encoding()},
              {"is_bigendian", m.is_bigendian()},
              {"step", m.step()},
              {"data", octets(m.data())}};
}

inline Json expected(const vigor::msg::ImageFrame& m) {
  std::vector<uint8_t> head(m.data().begin(), m.data().begin() + 16);
  Json data{{"length", m.data().size()}, {"head", array_of(head)}};
  return Json{{"stamp_ns", m.stamp_ns()},
              {"seq", m.seq()},
              {"frame_id", c_string(m.frame_id())},
              {"height", m.height()},
              {"width", m.width()},
              {"encoding", c_string(m.encoding())},
              {"is_bigendian", m.is_bigendian()},
              {"step", m.step()},
              {"data_size", m.data_size()},
              {"data", data}};
}

inline Json expected(const vigor::msg::CameraInfo& m) {
  return Json{{"header", expected(m.header())},
              {"height", m.height()},
              {"width", m.width()},
              {"distortion_model", m.distortion_model()},
              {"d", array_of(m.d())},
              {"k", array_of(m.k())},
              {"r", array_of(m.r())},
              {"p", array_of(m.p())},
              {"binning_x", m.binning_x()},
              {"binning_y", m.binning_y()}};
}

inline std::string name_of(vigor::msg::TrackingStatus s) {
  switch (s) {
    case vigor::msg::TRACKING_INITIALISING:
      return "TRACKING_INITIALISING";
    case vigor::msg::TRACKING_OK:
      return "TRACKING_OK";
    case vigor::msg::TRACKING_LOST:
      return "TRACKING_LOST";
  }
  return "?";
}

inline Json expected(const vigor::msg::TrackedPose& m) {
  return Json{{"header", expected(m.header())},     {"child_frame_id", m.child_frame_id()},
              {"image_seq", m.image_seq()},         {"translation", array_of(m.translation())},
              {"rotation", array_of(m.rotation())}, {"covariance", array_of(m.covariance())},
              {"nodes_sampled", m.nodes_sampled()}, {"nodes_matched", m.nodes_matched()},
              {"residual_px", m.residual_px()},     {"quality", m.quality()},
              {"status", name_of(m.status())},      {"reason", m.reason()}};
}

inline Json expected(const vigor::msg::ImagePoints& m) {
  Json points = Json::array();
  for (const auto& p : m.points()) {
    points.push_back(Json{
        {"id", p.id()}, {"u", p.u()}, {"v", p.v()}, {"valid", p.valid()}, {"sigma", p.sigma()}});
  }
  return Json{{"header", expected(m.header())},
              {"camera_id", m.camera_id()},
              {"image_seq", m.image_seq()},
              {"points", points}};
}

inline Json expected(const vigor::msg::VelocityScrew& m) {
  return Json{{"header", expected(m.header())},
              {"linear", array_of(m.linear())},
              {"angular", array_of(m.angular())},
              {"source_image_stamp_ns", m.source_image_stamp_ns()},
              {"source_image_seq", m.source_image_seq()},
              {"joint_state_stamp_ns", m.joint_state_stamp_ns()}};
}

inline Json expected(const vigor::msg::JointState& m) {
  return Json{{"header", expected(m.header())},
              {"cycle_index", m.cycle_index()},
              {"name", array_of(m.name())},
              {"position", array_of(m.position())},
              {"velocity", array_of(m.velocity())},
              {"commanded_velocity", array_of(m.commanded_velocity())}};
}

inline Json expected(const vigor::msg::RobotStatus& m) {
  static const char* const modes[] = {"ROBOT_DISCONNECTED", "ROBOT_DISARMED", "ROBOT_ARMED",
                                      "ROBOT_STOPPING",     "ROBOT_JOGGING",  "ROBOT_MOVING",
                                      "ROBOT_FAULT"};
  return Json{{"header", expected(m.header())},
              {"mode", modes[m.mode()]},
              {"controller_connected", m.controller_connected()},
              {"active_limits", m.active_limits()},
              {"fault_code", m.fault_code()},
              {"stop_reason", m.stop_reason()},
              {"jacobian_condition", m.jacobian_condition()},
              {"command_age_ms", m.command_age_ms()},
              {"commands_refused", m.commands_refused()}};
}

inline Json expected(const vigor::msg::Health& m) {
  static const char* const severities[] = {"HEALTH_OK", "HEALTH_WARNING", "HEALTH_CRITICAL",
                                           "HEALTH_FAILED"};
  Json stats = Json::array();
  for (const auto& kv : m.stats()) stats.push_back(Json{{"key", kv.key()}, {"value", kv.value()}});
  return Json{{"header", expected(m.header())},
              {"name", m.name()},
              {"pid", m.pid()},
              {"severity", severities[m.severity()]},
              {"message", m.message()},
              {"uptime_s", m.uptime_s()},
              {"stats", stats}};
}

inline Json expected(const vigor::msg::OperatorCommand& m) {
  static const char* const actions[] = {
      "OP_ARM",       "OP_DISARM",        "OP_STOP",    "OP_CLEAR",    "OP_TEACH",
      "OP_JOG_JOINT", "OP_JOG_CARTESIAN", "OP_MOVE_TO", "OP_SET_POSE", "OP_STEP_TURNTABLE"};
  return Json{
      {"header", expected(m.header())}, {"target", m.target()}, {"action", actions[m.action()]},
      {"values", array_of(m.values())}, {"text", m.text()},     {"issuer", m.issuer()}};
}

}  // namespace vigor::test
