#include "vigor/runtime/qos.hpp"

namespace vigor::runtime {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::Duration_t;

namespace {

Duration_t to_duration(std::chrono::milliseconds ms) {
  return Duration_t(static_cast<int32_t>(ms.count() / 1000),
                    static_cast<uint32_t>((ms.count() % 1000) * 1000000));
}

// Applies `kind` to the policies readers and writers share.
template <class Qos>
void apply_common(Qos& q, QosKind kind, std::chrono::milliseconds deadline) {
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.reliability().kind = RELIABLE_RELIABILITY_QOS;
  q.durability().kind = VOLATILE_DURABILITY_QOS;
  // Data sharing only for the plain image type: small samples gain nothing from it, and with a
  // KEEP_ALL history a reader that stops reading blocks its writer (measured with Fast DDS 2.9.1,
  // tests/dds_qos: with KEEP_LAST, as here, neither reliability nor data sharing blocks).
  q.data_sharing().off();
  switch (kind) {
    case QosKind::kImageFrame:
      q.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
      q.history().depth = 2;
      q.data_sharing().automatic();
      q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::PREALLOCATED_MEMORY_MODE;
      break;
    case QosKind::kImage:
      q.reliability().kind = BEST_EFFORT_RELIABILITY_QOS;
      q.history().depth = 2;
      q.endpoint().history_memory_policy =
          eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;
      break;
    case QosKind::kState:
      break;
    case QosKind::kCommand:
      if (deadline.count() > 0) q.deadline().period = to_duration(deadline);
      break;
    case QosKind::kLatched:
      q.durability().kind = TRANSIENT_LOCAL_DURABILITY_QOS;
      break;
    case QosKind::kEvent:
      q.history().depth = 16;
      break;
  }
}

}  // namespace

std::string to_string(QosKind kind) {
  switch (kind) {
    case QosKind::kImageFrame:
      return "image_frame";
    case QosKind::kImage:
      return "image";
    case QosKind::kState:
      return "state";
    case QosKind::kCommand:
      return "command";
    case QosKind::kLatched:
      return "latched";
    case QosKind::kEvent:
      return "event";
  }
  return "unknown";
}

DataWriterQos writer_qos(QosKind kind, std::chrono::milliseconds deadline) {
  // Not get_default_datawriter_qos() after setting fields: start from the defaults, then set.
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  apply_common(q, kind, deadline);
  // A writer must never wait long for a reader (reliable history is keep-last, so it overwrites).
  q.reliability().max_blocking_time = Duration_t(0, 10000000);
  if (kind == QosKind::kImage) {
    // Large compact frames are sent from Fast DDS's own thread so the camera loop never waits on
    // the network.
    q.publish_mode().kind = ASYNCHRONOUS_PUBLISH_MODE;
  }
  if (kind == QosKind::kEvent) {
    // A command sent by a short-lived program (vigor op) reaches a reader that matched the writer
    // but not yet been matched by it only through a repair, which the reader asks for after a
    // heartbeat: every 100 ms instead of Fast DDS's 3 s, so that the sender can wait for the
    // acknowledgments before it exits (test_doc_commands lost a TEACH this way).
    q.reliable_writer_qos().times.heartbeatPeriod = Duration_t(0, 100000000);
  }
  return q;
}

DataReaderQos reader_qos(QosKind kind, std::chrono::milliseconds deadline) {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  apply_common(q, kind, deadline);
  return q;
}

}  // namespace vigor::runtime
