#include "vigor/dds_raw/raw_publisher.hpp"

#include <algorithm>

#include "vigor/dds_raw/raw_subscriber.hpp"

namespace vigor::dds_raw {

using namespace eprosima::fastdds::dds;

DataWriterQos writer_qos_like(const EndpointInfo& original, int depth) {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = original.reliable ? RELIABLE_RELIABILITY_QOS : BEST_EFFORT_RELIABILITY_QOS;
  // As the runtime's writers: never wait long for a slow reader.
  q.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 10000000);
  q.durability().kind = original.durability == Durability::kVolatile
                            ? VOLATILE_DURABILITY_QOS
                            : TRANSIENT_LOCAL_DURABILITY_QOS;
  if (original.exclusive_ownership) q.ownership().kind = EXCLUSIVE_OWNERSHIP_QOS;
  if (original.deadline_ns >= 0) {
    q.deadline().period =
        eprosima::fastrtps::Duration_t(static_cast<int32_t>(original.deadline_ns / 1000000000LL),
                                       static_cast<uint32_t>(original.deadline_ns % 1000000000LL));
  }
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = std::max(1, depth);
  q.data_sharing().off();
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return q;
}

RawPublisher::RawPublisher(runtime::Participant& participant, const std::string& topic_name,
                           const std::string& type_name, const DataWriterQos& qos)
    : participant_(participant), topic_name_(topic_name) {
  Topic* topic = raw_topic(participant, topic_name, type_name, false);
  writer_ = participant.publisher()->create_datawriter(topic, qos);
  if (!writer_) throw runtime::DdsError("cannot create a raw writer on '" + topic_name + "'");
}

RawPublisher::~RawPublisher() { participant_.publisher()->delete_datawriter(writer_); }

bool RawPublisher::publish(std::span<const uint8_t> payload,
                           std::optional<int64_t> source_timestamp_ns) {
  sample_.payload.assign(payload.begin(), payload.end());
  if (!source_timestamp_ns) return writer_->write(&sample_);
  const int64_t ns = *source_timestamp_ns;
  const eprosima::fastrtps::Time_t stamp(static_cast<int32_t>(ns / 1000000000LL),
                                         static_cast<uint32_t>(ns % 1000000000LL));
  return writer_->write_w_timestamp(&sample_, HANDLE_NIL, stamp) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

int RawPublisher::matched() const {
  PublicationMatchedStatus status;
  writer_->get_publication_matched_status(status);
  return status.current_count;
}

}  // namespace vigor::dds_raw
