#pragma once
// A reader for a discovered topic of any type: hands each serialized payload (encapsulation
// header included) and its timestamps to a callback, with QoS the topic's writers accept.
//
// Cost: a raw reader cannot use data sharing (it needs the real, bounded type), so writers send
// it every sample through a transport. For the plain ImageFrame type that is 10 MB per frame
// copied through shared memory by the camera's writer — fine for a look with `topic echo`,
// too heavy to leave running; record the compact Image topics instead.
#include <array>
#include <atomic>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <functional>
#include <optional>
#include <span>

#include "vigor/dds_raw/raw_type.hpp"
#include "vigor/dds_raw/topic_graph.hpp"

namespace vigor::dds_raw {

struct RawSampleInfo {
  int64_t source_timestamp_ns = 0;     // writer's clock when written
  int64_t reception_timestamp_ns = 0;  // our clock when received
  uint64_t writer_sequence = 0;        // RTPS sequence number of the writer
  std::array<uint8_t, 16> writer_guid{};
};

struct RawReaderOptions {
  int history_depth = 16;
  std::optional<bool> reliable;         // default: reliable unless a writer is best effort
  std::optional<bool> transient_local;  // default: only if every writer is transient local
};

// The reader QoS that matches every writer of `topic` (reliability and durability as above,
// ownership as the writers', data sharing off, dynamic payload memory).
eprosima::fastdds::dds::DataReaderQos compatible_reader_qos(const TopicInfo& topic,
                                                            const RawReaderOptions& options = {});

// Registers a RawTopicDataType for `type_name` on `participant` and returns its topic. Throws
// DdsError if the participant already uses the generated type support for that name or the topic
// with another type.
eprosima::fastdds::dds::Topic* raw_topic(runtime::Participant& participant,
                                         const std::string& topic_name,
                                         const std::string& type_name, bool keyed);

class RawSubscriber : private eprosima::fastdds::dds::DataReaderListener {
 public:
  // Runs on a Fast DDS thread; the payload is valid only during the call.
  using Handler = std::function<void(std::span<const uint8_t> payload, const RawSampleInfo&)>;

  // `topic` as the TopicGraph discovered it (its type name and writers' QoS).
  RawSubscriber(runtime::Participant& participant, const TopicInfo& topic, Handler handler,
                const RawReaderOptions& options = {});
  ~RawSubscriber() override;
  RawSubscriber(const RawSubscriber&) = delete;
  RawSubscriber& operator=(const RawSubscriber&) = delete;

  const std::string& topic_name() const { return topic_name_; }
  const std::string& type_name() const { return type_name_; }
  int matched() const { return matched_.load(); }
  uint64_t received() const { return received_.load(); }
  // Samples the middleware knows it lost (best effort gaps, history overflow).
  uint64_t lost() const { return lost_.load(); }
  // Writers whose QoS this reader could not match.
  uint64_t incompatible() const { return incompatible_.load(); }
  eprosima::fastdds::dds::DataReader* dds() const { return reader_; }

 private:
  void on_data_available(eprosima::fastdds::dds::DataReader* reader) override;
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override;
  void on_sample_lost(eprosima::fastdds::dds::DataReader*,
                      const eprosima::fastdds::dds::SampleLostStatus& s) override;
  void on_requested_incompatible_qos(
      eprosima::fastdds::dds::DataReader*,
      const eprosima::fastdds::dds::RequestedIncompatibleQosStatus& s) override;

  runtime::Participant& participant_;
  std::string topic_name_;
  std::string type_name_;
  Handler handler_;
  RawSample sample_;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<int> matched_{0};
  std::atomic<uint64_t> received_{0};
  std::atomic<uint64_t> lost_{0};
  std::atomic<uint64_t> incompatible_{0};
};

}  // namespace vigor::dds_raw
