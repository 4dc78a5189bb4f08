// vigor_cyclone_echo: a third-party DDS program. It is built on Eclipse Cyclone DDS's C API with
// the types Cyclone's idlc generates from idl/vigor_msgs and links nothing of the project, so what
// it reads of a running cell is what another vendor's program would read: the wire types, names,
// representation and QoS docs/topics.md ("Joining from another DDS") promises.
//
// stdout: one JSON object per sample (or per discovered writer with --discover); stderr: logs.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "CameraInfo.h"
#include "Health.h"
#include "Image.h"
#include "ImagePoints.h"
#include "JointState.h"
#include "RobotStatus.h"
#include "TrackedPose.h"

using nlohmann::json;

namespace {

// Used when CYCLONEDDS_URI is not set. Cyclone's default is the first non-loopback interface,
// where a cell under deploy/dds/one-host.xml (UDPv4 on 127.0.0.1 only) is never heard.
constexpr const char* kLoopbackConfig =
    "<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces>"
    "</General>";

void log(const std::string& text) { std::cerr << "vigor_cyclone_echo: " << text << std::endl; }

// --- sample decoding ------------------------------------------------------------------------

// A char array of the IDL may be full (ImageFrame's are not NUL-terminated by the type).
template <std::size_t N>
std::string text(const char (&s)[N]) {
  return std::string(s, strnlen(s, N));
}

template <class Seq>
json doubles(const Seq& s) {
  return json(std::vector<double>(s._buffer, s._buffer + s._length));
}

template <std::size_t N>
json doubles(const double (&a)[N]) {
  return json(std::vector<double>(a, a + N));
}

// FNV-1a, 64 bits: cheap, and what the interop test computes on the Fast DDS side.
std::string checksum(const uint8_t* data, std::size_t size) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= data[i];
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

template <std::size_t N>
std::string enum_name(const char* const (&names)[N], int value) {
  if (value >= 0 && static_cast<std::size_t>(value) < N) return names[value];
  return "UNKNOWN(" + std::to_string(value) + ")";
}

json header(const vigor_msg_Header& h) {
  return {{"stamp_ns", h.stamp_ns}, {"frame_id", text(h.frame_id)}, {"seq", h.seq}};
}

void format_tracked_pose(const void* p, json& out) {
  static const char* const status[] = {"TRACKING_INITIALISING", "TRACKING_OK", "TRACKING_LOST"};
  const auto& m = *static_cast<const vigor_msg_TrackedPose*>(p);
  out["header"] = header(m.header);
  out["child_frame_id"] = text(m.child_frame_id);
  out["image_seq"] = m.image_seq;
  out["translation"] = doubles(m.translation);
  out["rotation"] = doubles(m.rotation);
  out["nodes_sampled"] = m.nodes_sampled;
  out["nodes_matched"] = m.nodes_matched;
  out["residual_px"] = m.residual_px;
  out["quality"] = m.quality;
  out["status"] = enum_name(status, m.status);
  out["reason"] = text(m.reason);
}

void format_joint_state(const void* p, json& out) {
  const auto& m = *static_cast<const vigor_msg_JointState*>(p);
  out["header"] = header(m.header);
  out["cycle_index"] = m.cycle_index;
  json names = json::array();
  for (uint32_t i = 0; i < m.name._length; ++i) names.push_back(text(m.name._buffer[i]));
  out["name"] = names;
  out["position"] = doubles(m.position);
  out["velocity"] = doubles(m.velocity);
  out["commanded_velocity"] = doubles(m.commanded_velocity);
}

void format_image(const void* p, json& out) {
  const auto& m = *static_cast<const vigor_msg_Image*>(p);
  out["header"] = header(m.header);
  out["width"] = m.width;
  out["height"] = m.height;
  out["encoding"] = text(m.encoding);
  out["is_bigendian"] = m.is_bigendian;
  out["step"] = m.step;
  out["data_length"] = m.data._length;
  out["checksum"] = checksum(m.data._buffer, m.data._length);
}

void format_image_frame(const void* p, json& out) {
  const auto& m = *static_cast<const vigor_msg_ImageFrame*>(p);
  out["header"] = {{"stamp_ns", m.stamp_ns}, {"frame_id", text(m.frame_id)}, {"seq", m.seq}};
  out["width"] = m.width;
  out["height"] = m.height;
  out["encoding"] = text(m.encoding);
  out["is_bigendian"] = m.is_bigendian;
  out["step"] = m.step;
  const std::size_t used = std::min<std::size_t>(m.data_size, sizeof m.data);
  out["data_length"] = m.data_size;
  out["checksum"] = checksum(m.data, used);
}

void format_robot_status(const void* p, json& out) {
  static const char* const modes[] = {"ROBOT_DISCONNECTED", "ROBOT_DISARMED", "ROBOT_ARMED",
                                      "ROBOT_STOPPING",     "ROBOT_JOGGING",  "ROBOT_MOVING",
                                      "ROBOT_FAULT"};
  const auto& m = *static_cast<const vigor_msg_RobotStatus*>(p);
  out["header"] = header(m.header);
  out["mode"] = enum_name(modes, m.mode);
  out["controller_connected"] = m.controller_connected;
  out["active_limits"] = m.active_limits;
  out["fault_code"] = m.fault_code;
  out["stop_reason"] = text(m.stop_reason);
  out["jacobian_condition"] = m.jacobian_condition;
  out["command_age_ms"] = m.command_age_ms;
  out["commands_refused"] = m.commands_refused;
}

void format_health(const void* p, json& out) {
  static const char* const severities[] = {"HEALTH_OK", "HEALTH_WARNING", "HEALTH_CRITICAL",
                                           "HEALTH_FAILED"};
  const auto& m = *static_cast<const vigor_msg_Health*>(p);
  out["header"] = header(m.header);
  out["name"] = text(m.name);
  out["pid"] = m.pid;
  out["severity"] = enum_name(severities, m.severity);
  out["message"] = text(m.message);
  out["uptime_s"] = m.uptime_s;
  json stats = json::object();
  for (uint32_t i = 0; i < m.stats._length; ++i) {
    stats[text(m.stats._buffer[i].key)] = m.stats._buffer[i].value;
  }
  out["stats"] = stats;
}

void format_camera_info(const void* p, json& out) {
  const auto& m = *static_cast<const vigor_msg_CameraInfo*>(p);
  out["header"] = header(m.header);
  out["width"] = m.width;
  out["height"] = m.height;
  out["distortion_model"] = text(m.distortion_model);
  out["d"] = doubles(m.d);
  out["k"] = doubles(m.k);
  out["r"] = doubles(m.r);
  out["p"] = doubles(m.p);
  out["binning_x"] = m.binning_x;
  out["binning_y"] = m.binning_y;
}

void format_image_points(const void* p, json& out) {
  const auto& m = *static_cast<const vigor_msg_ImagePoints*>(p);
  out["header"] = header(m.header);
  out["camera_id"] = text(m.camera_id);
  out["image_seq"] = m.image_seq;
  json points = json::array();
  for (uint32_t i = 0; i < m.points._length; ++i) {
    const auto& pt = m.points._buffer[i];
    points.push_back(
        {{"id", pt.id}, {"u", pt.u}, {"v", pt.v}, {"valid", pt.valid}, {"sigma", pt.sigma}});
  }
  out["points"] = points;
}

struct TypeEntry {
  const dds_topic_descriptor_t* descriptor;
  const char* qos_kind;  // the kind its topics have in docs/topics.md
  void (*format)(const void* sample, json& out);
};

// The compact topics' types (and ImageFrame, to show what a reader of the plain frames gets).
// Not VelocityScrew nor OperatorCommand: a reader of the cell has no use for them.
const std::map<std::string, TypeEntry>& types() {
  static const std::map<std::string, TypeEntry> t = {
      {"TrackedPose", {&vigor_msg_TrackedPose_desc, "state", format_tracked_pose}},
      {"JointState", {&vigor_msg_JointState_desc, "state", format_joint_state}},
      {"ImagePoints", {&vigor_msg_ImagePoints_desc, "state", format_image_points}},
      {"Image", {&vigor_msg_Image_desc, "image", format_image}},
      {"ImageFrame", {&vigor_msg_ImageFrame_desc, "image_frame", format_image_frame}},
      {"RobotStatus", {&vigor_msg_RobotStatus_desc, "latched", format_robot_status}},
      {"Health", {&vigor_msg_Health_desc, "latched", format_health}},
      {"CameraInfo", {&vigor_msg_CameraInfo_desc, "latched", format_camera_info}},
  };
  return t;
}

// --- QoS --------------------------------------------------------------------------------------

// docs/topics.md's QoS kinds, reader side (common/runtime/src/qos.cpp).
struct QosKind {
  bool reliable;
  int32_t depth;
  bool transient_local;
};

const std::map<std::string, QosKind>& qos_kinds() {
  static const std::map<std::string, QosKind> k = {
      {"image_frame", {false, 2, false}}, {"image", {false, 2, false}},
      {"state", {true, 1, false}},        {"command", {true, 1, false}},
      {"latched", {true, 1, true}},       {"event", {true, 16, false}},
  };
  return k;
}

std::string policy_name(uint32_t id) {
  switch (static_cast<dds_qos_policy_id_t>(id)) {
    case DDS_DURABILITY_QOS_POLICY_ID:
      return "DURABILITY";
    case DDS_DEADLINE_QOS_POLICY_ID:
      return "DEADLINE";
    case DDS_LATENCYBUDGET_QOS_POLICY_ID:
      return "LATENCY_BUDGET";
    case DDS_OWNERSHIP_QOS_POLICY_ID:
      return "OWNERSHIP";
    case DDS_LIVELINESS_QOS_POLICY_ID:
      return "LIVELINESS";
    case DDS_RELIABILITY_QOS_POLICY_ID:
      return "RELIABILITY";
    case DDS_DESTINATIONORDER_QOS_POLICY_ID:
      return "DESTINATION_ORDER";
    case DDS_PRESENTATION_QOS_POLICY_ID:
      return "PRESENTATION";
    case DDS_PARTITION_QOS_POLICY_ID:
      return "PARTITION";
    case DDS_DATA_REPRESENTATION_QOS_POLICY_ID:
      return "DATA_REPRESENTATION";
    case DDS_TYPE_CONSISTENCY_ENFORCEMENT_QOS_POLICY_ID:
      return "TYPE_CONSISTENCY_ENFORCEMENT";
    default:
      return "policy " + std::to_string(id);
  }
}

std::string representation_name(int16_t r) {
  switch (r) {
    case DDS_DATA_REPRESENTATION_XCDR1:
      return "XCDR1";
    case DDS_DATA_REPRESENTATION_XML:
      return "XML";
    case DDS_DATA_REPRESENTATION_XCDR2:
      return "XCDR2";
  }
  return std::to_string(r);
}

// The RTPS encapsulation identifier that starts every serialized payload.
std::string encapsulation_name(const unsigned char hdr[2]) {
  switch ((hdr[0] << 8) | hdr[1]) {
    case 0x0000:
      return "CDR_BE";
    case 0x0001:
      return "CDR_LE";
    case 0x0002:
      return "PL_CDR_BE";
    case 0x0003:
      return "PL_CDR_LE";
    case 0x0006:
      return "CDR2_BE";
    case 0x0007:
      return "CDR2_LE";
    case 0x0008:
      return "D_CDR2_BE";
    case 0x0009:
      return "D_CDR2_LE";
    case 0x000a:
      return "PL_CDR2_BE";
    case 0x000b:
      return "PL_CDR2_LE";
  }
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02x%02x", hdr[0], hdr[1]);
  return buf;
}

// A reader's QoS, or what a remote endpoint announced in discovery (`remote`). Cyclone fills in
// the default of a policy a remote left out; history is left out here because Fast DDS 2.9 does
// not send it (RTPS does not require it), so "keep_last 1" would be Cyclone's guess, not the
// writer's depth. Data representation: an absent one means XCDR1 (DDS-XTypes 7.6.3.1.1).
json qos_json(const dds_qos_t* q, bool remote) {
  json out;
  dds_reliability_kind_t rel;
  dds_duration_t blocking;
  if (dds_qget_reliability(q, &rel, &blocking)) {
    out["reliability"] = rel == DDS_RELIABILITY_RELIABLE ? "reliable" : "best_effort";
  }
  dds_durability_kind_t dur;
  if (dds_qget_durability(q, &dur)) {
    static const char* const names[] = {"volatile", "transient_local", "transient", "persistent"};
    out["durability"] = names[dur];
  }
  dds_duration_t deadline;
  if (dds_qget_deadline(q, &deadline)) {
    out["deadline_ms"] = deadline == DDS_INFINITY ? json(nullptr) : json(deadline / 1e6);
  }
  dds_history_kind_t hist;
  int32_t depth;
  if (!remote && dds_qget_history(q, &hist, &depth)) {
    out["history"] =
        hist == DDS_HISTORY_KEEP_ALL ? "keep_all" : "keep_last " + std::to_string(depth);
  }
  uint32_t n = 0;
  dds_data_representation_id_t* values = nullptr;
  if (dds_qget_data_representation(q, &n, &values)) {
    json reps = json::array();
    for (uint32_t i = 0; i < n; ++i) reps.push_back(representation_name(values[i]));
    out["data_representation"] = reps;
    dds_free(values);
  } else {
    out["data_representation"] = nullptr;
  }
  char** parts = nullptr;
  if (dds_qget_partition(q, &n, &parts)) {
    json p = json::array();
    for (uint32_t i = 0; i < n; ++i) {
      p.push_back(parts[i]);
      dds_free(parts[i]);
    }
    dds_free(parts);
    out["partition"] = p;
  }
  dds_ownership_kind_t own;
  if (dds_qget_ownership(q, &own)) {
    out["ownership"] = own == DDS_OWNERSHIP_EXCLUSIVE ? "exclusive" : "shared";
  }
  return out;
}

std::string guid_text(const dds_guid_t& g) {
  std::string s;
  char buf[4];
  for (int i = 0; i < 16; ++i) {
    std::snprintf(buf, sizeof buf, "%02x", g.v[i]);
    s += buf;
    if (i == 11) s += '|';
  }
  return s;
}

json endpoint_json(dds_builtintopic_endpoint_t& e) {
  json out = {{"topic", e.topic_name}, {"type_name", e.type_name}, {"guid", guid_text(e.key)}};
  // Without XTypes type information the two sides match on the type name alone: nobody checks
  // that the layouts agree.
  const dds_typeinfo_t* info = nullptr;
  out["type_information"] =
      dds_builtintopic_get_endpoint_type_info(&e, &info) == DDS_RETCODE_OK && info != nullptr;
  out["qos"] = qos_json(e.qos, true);
  return out;
}

std::string print(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g s", s);
  return buf;
}

// --- the run ----------------------------------------------------------------------------------

struct Options {
  int domain = -1;
  std::string topic;
  std::string type;
  std::string qos;
  std::string representation = "default";
  double deadline_ms = 0;
  uint64_t count = 1;
  double timeout_s = 10;
  bool discover = false;
};

// Writers of the topic seen in discovery, matched or not: what to say when nothing comes.
class WriterDirectory {
 public:
  explicit WriterDirectory(dds_entity_t participant)
      : reader_(
            dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr)) {
    if (reader_ < 0) {
      throw std::runtime_error(std::string("cannot read DCPSPublication: ") +
                               dds_strretcode(reader_));
    }
  }
  // Takes what discovery brought; calls `seen` for each new live writer of `topic` ("" = any).
  template <class F>
  void poll(const std::string& topic, F&& seen) {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    for (;;) {
      const dds_return_t n = dds_take(reader_, samples, infos, 16, 16);
      if (n <= 0) break;
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        auto& e = *static_cast<dds_builtintopic_endpoint_t*>(samples[i]);
        if (!topic.empty() && topic != e.topic_name) continue;
        const std::string guid = guid_text(e.key);
        if (!guids_.insert(guid).second) continue;
        type_names_.insert(e.type_name);
        seen(e);
      }
      dds_return_loan(reader_, samples, n);
    }
  }
  std::size_t size() const { return guids_.size(); }
  const std::set<std::string>& type_names() const { return type_names_; }

 private:
  dds_entity_t reader_;
  std::set<std::string> guids_;
  std::set<std::string> type_names_;
};

dds_entity_t create_participant(int domain) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  if (!uri || !*uri) {
    log("CYCLONEDDS_URI is not set: using " + std::string(kLoopbackConfig));
    const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(domain), kLoopbackConfig);
    if (d < 0) throw std::runtime_error(std::string("dds_create_domain: ") + dds_strretcode(d));
  }
  const dds_entity_t p =
      dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  if (p < 0) throw std::runtime_error(std::string("dds_create_participant: ") + dds_strretcode(p));
  return p;
}

int run_discover(const Options& o, dds_entity_t participant) {
  WriterDirectory writers(participant);
  const dds_time_t until = dds_time() + static_cast<dds_duration_t>(o.timeout_s * 1e9);
  uint64_t printed = 0;
  while (dds_time() < until && printed < o.count) {
    writers.poll(o.topic, [&](dds_builtintopic_endpoint_t& e) {
      if (printed >= o.count) return;
      std::cout << print(endpoint_json(e)) << std::endl;
      ++printed;
    });
    dds_sleepfor(DDS_MSECS(20));
  }
  if (printed < o.count) {
    log("timeout after " + seconds(o.timeout_s) + ": " + std::to_string(printed) + " of " +
        std::to_string(o.count) + " writers" + (o.topic.empty() ? "" : " of '" + o.topic + "'") +
        " discovered on domain " + std::to_string(o.domain));
    return 1;
  }
  return 0;
}

dds_qos_t* reader_qos(const Options& o) {
  const QosKind& k = qos_kinds().at(o.qos);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, k.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, k.depth);
  dds_qset_durability(q,
                      k.transient_local ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  // A reader's requested deadline matches only writers that offer one no longer (the cell's
  // screw writers offer theirs); 0 requests none, which matches every writer.
  if (o.deadline_ms > 0) {
    dds_qset_deadline(q, static_cast<dds_duration_t>(o.deadline_ms * 1e6));
  }
  if (o.representation != "default") {
    const dds_data_representation_id_t r =
        o.representation == "xcdr1" ? DDS_DATA_REPRESENTATION_XCDR1 : DDS_DATA_REPRESENTATION_XCDR2;
    dds_qset_data_representation(q, 1, &r);
  }
  return q;
}

int run_echo(const Options& o, dds_entity_t participant) {
  const TypeEntry& type = types().at(o.type);
  const dds_entity_t topic =
      dds_create_topic(participant, type.descriptor, o.topic.c_str(), nullptr, nullptr);
  if (topic < 0)
    throw std::runtime_error(std::string("dds_create_topic: ") + dds_strretcode(topic));
  dds_qos_t* qos = reader_qos(o);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (reader < 0) {
    throw std::runtime_error(std::string("dds_create_reader: ") + dds_strretcode(reader));
  }
  {
    // What this reader announces, as it announces it (Cyclone fills in the defaults).
    dds_qos_t* actual = dds_create_qos();
    dds_get_qos(reader, actual);
    log("reader on '" + o.topic + "', type '" + type.descriptor->m_typename + "', QoS kind " +
        o.qos + ": " + print(qos_json(actual, false)));
    dds_delete_qos(actual);
  }
  WriterDirectory writers(participant);

  const dds_entity_t waitset = dds_create_waitset(participant);
  const dds_entity_t data = dds_create_readcondition(reader, DDS_ANY_STATE);
  dds_waitset_attach(waitset, data, 0);
  dds_set_status_mask(reader, DDS_SUBSCRIPTION_MATCHED_STATUS |
                                  DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS | DDS_SAMPLE_LOST_STATUS |
                                  DDS_SAMPLE_REJECTED_STATUS);
  dds_waitset_attach(waitset, reader, 1);

  const dds_time_t until = dds_time() + static_cast<dds_duration_t>(o.timeout_s * 1e9);
  void* sample = dds_alloc(type.descriptor->m_size);
  uint64_t printed = 0, lost = 0;
  std::optional<std::string> incompatible;
  int32_t matched = 0;
  while (printed < o.count && dds_time() < until) {
    dds_waitset_wait_until(waitset, nullptr, 0, std::min(until, dds_time() + DDS_MSECS(200)));
    writers.poll(o.topic, [&](dds_builtintopic_endpoint_t& e) {
      log("discovered a writer of '" + o.topic + "': " + print(endpoint_json(e)));
    });
    uint32_t status = 0;
    dds_take_status(reader, &status,
                    DDS_SUBSCRIPTION_MATCHED_STATUS | DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS |
                        DDS_SAMPLE_LOST_STATUS | DDS_SAMPLE_REJECTED_STATUS);
    if (status & DDS_SUBSCRIPTION_MATCHED_STATUS) {
      dds_subscription_matched_status_t s;
      dds_get_subscription_matched_status(reader, &s);
      matched = static_cast<int32_t>(s.current_count);
      if (s.current_count_change > 0) {
        if (dds_builtintopic_endpoint_t* e =
                dds_get_matched_publication_data(reader, s.last_publication_handle)) {
          log("matched a writer: " + print(endpoint_json(*e)));
          dds_builtintopic_free_endpoint(e);
        }
      }
    }
    if (status & DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS) {
      dds_requested_incompatible_qos_status_t s;
      dds_get_requested_incompatible_qos_status(reader, &s);
      incompatible = policy_name(s.last_policy_id);
      log("a writer offers an incompatible QoS: " + *incompatible + " (" +
          std::to_string(s.total_count) + " writers so far)");
    }
    if (status & DDS_SAMPLE_LOST_STATUS) {
      dds_sample_lost_status_t s;
      dds_get_sample_lost_status(reader, &s);
      lost = s.total_count;
    }
    if (status & DDS_SAMPLE_REJECTED_STATUS) {
      dds_sample_rejected_status_t s;
      dds_get_sample_rejected_status(reader, &s);
      log("samples rejected: " + std::to_string(s.total_count));
    }
    while (printed < o.count) {
      struct ddsi_serdata* sd = nullptr;
      dds_sample_info_t info;
      if (dds_takecdr(reader, &sd, 1, &info, DDS_ANY_STATE) <= 0) break;
      if (info.valid_data) {
        unsigned char hdr[4] = {};
        ddsi_serdata_to_ser(sd, 0, sizeof hdr, hdr);
        const uint32_t size = ddsi_serdata_size(sd);
        if (ddsi_serdata_to_sample(sd, sample, nullptr, nullptr)) {
          json out = {{"topic", o.topic},
                      {"type", type.descriptor->m_typename},
                      {"encapsulation", encapsulation_name(hdr)},
                      {"serialized_size", size},
                      {"source_timestamp_ns", info.source_timestamp}};
          type.format(sample, out);
          std::cout << print(out) << std::endl;
          ++printed;
        } else {
          log("a sample of " + std::to_string(size) + " bytes did not decode as " +
              type.descriptor->m_typename);
        }
        dds_sample_free(sample, type.descriptor, DDS_FREE_CONTENTS);
        std::memset(sample, 0, type.descriptor->m_size);
      }
      ddsi_serdata_unref(sd);
    }
  }
  dds_free(sample);
  if (printed >= o.count) return 0;

  std::string why = "timeout after " + seconds(o.timeout_s) + ": " + std::to_string(printed) +
                    " of " + std::to_string(o.count) + " samples of '" + o.topic +
                    "' (reader type '" + type.descriptor->m_typename + "', QoS kind " + o.qos + ")";
  if (incompatible) {
    why += "; a writer offers an incompatible QoS: " + *incompatible;
  } else if (matched > 0) {
    why += "; " + std::to_string(matched) + " writer(s) matched" +
           (lost ? ", " + std::to_string(lost) + " samples lost" : std::string());
  } else if (writers.size() > 0) {
    std::string names;
    for (const auto& n : writers.type_names()) names += (names.empty() ? "'" : ", '") + n + "'";
    why += "; " + std::to_string(writers.size()) + " writer(s) discovered (type " + names +
           ") but none matched";
  } else {
    why += "; no writer of this topic discovered on domain " + std::to_string(o.domain) +
           " (is the cell running, and is Cyclone on its interface? see CYCLONEDDS_URI)";
  }
  log(why);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "Reads one topic of a running VIGOR-DDS cell through Eclipse Cyclone DDS and prints each "
      "sample as one JSON object per line on stdout (logs on stderr). Exits 1 when --count "
      "samples did not come within --timeout-s (saying why), 2 on a usage error. Network: "
      "$CYCLONEDDS_URI, or lo with multicast "
      "when it is not set.",
      "vigor_cyclone_echo"};
  std::vector<std::string> type_names;
  for (const auto& [name, entry] : types()) type_names.push_back(name);
  std::vector<std::string> kind_names;
  for (const auto& [name, kind] : qos_kinds()) kind_names.push_back(name);
  app.add_option("--domain", o.domain, "DDS domain id (default: $VIGOR_DOMAIN_ID, else 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--topic", o.topic, "topic name, e.g. tracker/pose");
  app.add_option("--type", o.type, "the topic's type (vigor::msg::...)")
      ->check(CLI::IsMember(type_names));
  app.add_option("--qos", o.qos,
                 "QoS kind of the reader, as docs/topics.md names them (default: the kind of "
                 "--type's topics)")
      ->check(CLI::IsMember(kind_names));
  app.add_option("--deadline-ms", o.deadline_ms,
                 "requested deadline, ms (default 0: none requested, any writer matches)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--data-representation", o.representation,
                 "what the reader accepts (default: Cyclone's choice for the type)")
      ->check(CLI::IsMember({"default", "xcdr1", "xcdr2"}));
  app.add_option("--count", o.count, "stop after this many samples (writers with --discover)")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40));
  app.add_option("--timeout-s", o.timeout_s, "give up (exit 1) after this long, seconds")
      ->check(CLI::Range(0.001, 86400.0));
  app.add_flag("--discover", o.discover,
               "print the writers of --topic (any topic without it) as discovery announces them, "
               "type name and QoS, instead of samples");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is 0; a bad flag is a usage error (2), as a missing --topic below.
    return app.exit(e) == 0 ? 0 : 2;
  }

  if (!o.discover) {
    if (o.topic.empty() || o.type.empty()) {
      std::cerr << "vigor_cyclone_echo: --topic and --type are required (or --discover)\n"
                << app.help();
      return 2;
    }
    if (o.qos.empty()) o.qos = types().at(o.type).qos_kind;
  }
  if (o.domain < 0) {
    const char* env = std::getenv("VIGOR_DOMAIN_ID");
    o.domain = env && *env ? std::atoi(env) : 0;
    if (o.domain < 0 || o.domain > 232) {
      log("VIGOR_DOMAIN_ID must be 0..232");
      return 2;
    }
  }
  try {
    const dds_entity_t participant = create_participant(o.domain);
    const int rc = o.discover ? run_discover(o, participant) : run_echo(o, participant);
    dds_delete(DDS_CYCLONEDDS_HANDLE);
    return rc;
  } catch (const std::exception& e) {
    log(e.what());
    dds_delete(DDS_CYCLONEDDS_HANDLE);
    return 1;
  }
}
