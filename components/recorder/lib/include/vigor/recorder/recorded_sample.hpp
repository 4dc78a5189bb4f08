#pragma once
// One received sample on its way from a DDS listener to the file (or to the snapshot ring).
#include <cstddef>
#include <cstdint>
#include <vector>
#include <vigor/mcap/records.hpp>

namespace vigor::recorder {

struct RecordedSample {
  std::size_t topic_key = 0;         // the recorder's index of the topic
  mcap::Timestamp log_time = 0;      // reception, ns since the Unix epoch
  mcap::Timestamp publish_time = 0;  // the writer's source stamp
  std::uint32_t sequence = 0;        // RTPS sequence number (low 32 bits)
  std::vector<std::uint8_t> data;    // serialized payload, encapsulation header included
};

}  // namespace vigor::recorder
