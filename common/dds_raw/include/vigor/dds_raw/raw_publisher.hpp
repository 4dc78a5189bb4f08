#pragma once
// A writer of serialized payloads under any type name: republishes recorded samples byte for
// byte, so typed readers receive them as if the original writer had sent them.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <optional>
#include <span>

#include "vigor/dds_raw/raw_type.hpp"
#include "vigor/dds_raw/topic_graph.hpp"

namespace vigor::dds_raw {

// A writer QoS like the original writer's (reliability, durability, ownership, deadline), keep
// last `depth`, no data sharing (a raw type is unbounded), dynamic payload memory.
eprosima::fastdds::dds::DataWriterQos writer_qos_like(const EndpointInfo& original, int depth = 16);

class RawPublisher {
 public:
  RawPublisher(runtime::Participant& participant, const std::string& topic_name,
               const std::string& type_name, const eprosima::fastdds::dds::DataWriterQos& qos);
  ~RawPublisher();
  RawPublisher(const RawPublisher&) = delete;
  RawPublisher& operator=(const RawPublisher&) = delete;

  // `payload` with its encapsulation header; `source_timestamp_ns` (the recorded publish time)
  // becomes the sample's source timestamp, else the writer stamps it now.
  bool publish(std::span<const uint8_t> payload,
               std::optional<int64_t> source_timestamp_ns = std::nullopt);
  int matched() const;
  eprosima::fastdds::dds::DataWriter* dds() const { return writer_; }

 private:
  runtime::Participant& participant_;
  std::string topic_name_;
  RawSample sample_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

}  // namespace vigor::dds_raw
