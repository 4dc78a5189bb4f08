#pragma once
// The QoS intents of the design, one per kind of topic (docs/topics.md lists which topic uses
// which). Transports and discovery come from the participant's XML profile (deploy/dds/).
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <chrono>
#include <string>

namespace vigor::runtime {

enum class QosKind {
  // Camera frames, plain type, one host: best effort, keep last 2, data sharing with loans.
  // Best effort so that a stalled reader never blocks the camera (it just misses frames).
  kImageFrame,
  // Camera frames, compact type (between hosts, recordings): best effort, keep last 2, no data
  // sharing (it would need a bounded type and preallocate the largest frame).
  kImage,
  // Poses, points, joint state: reliable, keep last 1 (only the newest matters).
  kState,
  // Velocity commands: reliable, keep last 1, with a deadline the reader requests.
  kCommand,
  // Status, health, camera info: reliable, transient local, keep last 1 (late joiners see it).
  kLatched,
  // Operator commands: reliable, keep last 16, volatile (a late joiner must not replay an ARM).
  kEvent,
};

std::string to_string(QosKind kind);

eprosima::fastdds::dds::DataWriterQos writer_qos(QosKind kind,
                                                 std::chrono::milliseconds deadline = {});
eprosima::fastdds::dds::DataReaderQos reader_qos(QosKind kind,
                                                 std::chrono::milliseconds deadline = {});

}  // namespace vigor::runtime
