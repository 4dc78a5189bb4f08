#include "vigor/dds_raw/raw_subscriber.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

namespace vigor::dds_raw {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

DataReaderQos compatible_reader_qos(const TopicInfo& topic, const RawReaderOptions& options) {
  const auto& writers = topic.writers;
  // A best-effort reader matches any writer; a reliable one only reliable writers.
  const bool all_reliable =
      !writers.empty() &&
      std::all_of(writers.begin(), writers.end(), [](const auto& w) { return w.reliable; });
  // Likewise volatile matches any writer, transient local only writers that keep history.
  const bool all_keep =
      !writers.empty() && std::all_of(writers.begin(), writers.end(), [](const auto& w) {
        return w.durability != Durability::kVolatile;
      });
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  q.reliability().kind = options.reliable.value_or(all_reliable) ? RELIABLE_RELIABILITY_QOS
                                                                 : BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = options.transient_local.value_or(all_keep) ? TRANSIENT_LOCAL_DURABILITY_QOS
                                                                   : VOLATILE_DURABILITY_QOS;
  // Ownership must be equal on both sides; writers of one topic normally agree.
  if (!writers.empty() && writers.front().exclusive_ownership) {
    q.ownership().kind = EXCLUSIVE_OWNERSHIP_QOS;
  }
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = std::max(1, options.history_depth);
  q.data_sharing().off();
  // Payload sizes are unknown up front (a raw type is unbounded): allocate per sample, reuse.
  q.endpoint().history_memory_policy = eprosima::fastrtps::rtps::DYNAMIC_REUSABLE_MEMORY_MODE;
  return q;
}

Topic* raw_topic(runtime::Participant& participant, const std::string& topic_name,
                 const std::string& type_name, bool keyed) {
  TypeSupport existing = participant.dds()->find_type(type_name);
  if (!existing.empty() && !is_raw(existing.get())) {
    throw runtime::DdsError("type '" + type_name +
                            "' already has its generated type support in "
                            "participant '" +
                            participant.name() + "': raw access to topic '" + topic_name +
                            "' needs a participant of its own");
  }
  Topic* topic = participant.topic(
      topic_name,
      existing.empty() ? TypeSupport(new RawTopicDataType(type_name, keyed)) : existing);
  if (topic->get_type_name() != type_name) {
    throw runtime::DdsError("topic '" + topic_name + "' already exists in participant '" +
                            participant.name() + "' with type '" + topic->get_type_name() +
                            "', not '" + type_name + "'");
  }
  return topic;
}

RawSubscriber::RawSubscriber(runtime::Participant& participant, const TopicInfo& topic,
                             Handler handler, const RawReaderOptions& options)
    : participant_(participant),
      topic_name_(topic.name),
      type_name_(topic.type_name),
      handler_(std::move(handler)) {
  if (type_name_.empty()) throw runtime::DdsError("topic '" + topic_name_ + "' has no known type");
  const bool keyed = std::any_of(topic.writers.begin(), topic.writers.end(),
                                 [](const auto& w) { return w.keyed; });
  Topic* dds_topic = raw_topic(participant, topic_name_, type_name_, keyed);
  const DataReaderQos qos = compatible_reader_qos(topic, options);
  reader_ = participant.subscriber()->create_datareader(dds_topic, qos, this, StatusMask::all());
  if (!reader_) throw runtime::DdsError("cannot create a raw reader on '" + topic_name_ + "'");
  spdlog::debug(
      "raw reader on '{}' ({}): {} {}", topic_name_, type_name_,
      qos.reliability().kind == RELIABLE_RELIABILITY_QOS ? "reliable" : "best effort",
      qos.durability().kind == TRANSIENT_LOCAL_DURABILITY_QOS ? "transient local" : "volatile");
}

RawSubscriber::~RawSubscriber() {
  reader_->set_listener(nullptr);
  participant_.subscriber()->delete_datareader(reader_);
}

void RawSubscriber::on_data_available(DataReader* reader) {
  SampleInfo info;
  while (reader->take_next_sample(&sample_, &info) == ReturnCode_t::RETCODE_OK) {
    if (!info.valid_data) continue;
    ++received_;
    RawSampleInfo meta;
    meta.source_timestamp_ns = info.source_timestamp.to_ns();
    meta.reception_timestamp_ns = info.reception_timestamp.to_ns();
    meta.writer_sequence = info.sample_identity.sequence_number().to64long();
    const auto& guid = info.sample_identity.writer_guid();
    std::memcpy(meta.writer_guid.data(), guid.guidPrefix.value, 12);
    std::memcpy(meta.writer_guid.data() + 12, guid.entityId.value, 4);
    handler_(sample_.payload, meta);
  }
}

void RawSubscriber::on_subscription_matched(DataReader*, const SubscriptionMatchedStatus& s) {
  matched_ = s.current_count;
}

void RawSubscriber::on_sample_lost(DataReader*, const SampleLostStatus& s) {
  lost_ = static_cast<uint64_t>(s.total_count);
}

void RawSubscriber::on_requested_incompatible_qos(DataReader*,
                                                  const RequestedIncompatibleQosStatus& s) {
  incompatible_ = static_cast<uint64_t>(s.total_count);
  spdlog::warn("raw reader on '{}': a writer's QoS is incompatible (policy id {})", topic_name_,
               s.last_policy_id);
}

}  // namespace vigor::dds_raw
