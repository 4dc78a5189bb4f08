#include "vigor/dds_raw/topic_graph.hpp"

#include <fastdds/rtps/participant/ParticipantDiscoveryInfo.h>
#include <fastdds/rtps/reader/ReaderDiscoveryInfo.h>
#include <fastdds/rtps/writer/WriterDiscoveryInfo.h>

#include <algorithm>
#include <cstdio>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <set>
#include <sstream>
#include <thread>

namespace vigor::dds_raw {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::GUID_t;
using eprosima::fastrtps::rtps::GuidPrefix_t;
using eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
using eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
using eprosima::fastrtps::rtps::WriterDiscoveryInfo;

namespace {

template <class T>
std::string text_of(const T& value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

Durability durability_of(DurabilityQosPolicyKind kind) {
  switch (kind) {
    case TRANSIENT_LOCAL_DURABILITY_QOS:
      return Durability::kTransientLocal;
    case TRANSIENT_DURABILITY_QOS:
      return Durability::kTransient;
    case PERSISTENT_DURABILITY_QOS:
      return Durability::kPersistent;
    default:
      return Durability::kVolatile;
  }
}

int64_t nanoseconds(const eprosima::fastrtps::Duration_t& d) {
  if (d == eprosima::fastrtps::c_TimeInfinite) return -1;
  return static_cast<int64_t>(d.seconds) * 1000000000LL + d.nanosec;
}

// The fields readers and writers share (their QoS classes differ but name them alike).
template <class ProxyData>
EndpointInfo endpoint_of(const ProxyData& data) {
  EndpointInfo e;
  e.guid = text_of(data.guid());
  e.participant_guid = text_of(data.guid().guidPrefix);
  e.topic_name = data.topicName().to_string();
  e.type_name = data.typeName().to_string();
  e.keyed = data.topicKind() == eprosima::fastrtps::rtps::WITH_KEY;
  e.reliable = data.m_qos.m_reliability.kind == RELIABLE_RELIABILITY_QOS;
  e.durability = durability_of(data.m_qos.m_durability.kind);
  e.exclusive_ownership = data.m_qos.m_ownership.kind == EXCLUSIVE_OWNERSHIP_QOS;
  e.deadline_ns = nanoseconds(data.m_qos.m_deadline.period);
  for (auto it = data.m_qos.m_partition.begin(); it != data.m_qos.m_partition.end(); ++it) {
    e.partitions.emplace_back(it->name());
  }
  return e;
}

}  // namespace

std::string to_string(Durability d) {
  switch (d) {
    case Durability::kVolatile:
      return "volatile";
    case Durability::kTransientLocal:
      return "transient_local";
    case Durability::kTransient:
      return "transient";
    case Durability::kPersistent:
      return "persistent";
  }
  return "?";
}

std::string EndpointInfo::qos_summary() const {
  // Appended piecewise: GCC 12 warns falsely (-Wrestrict) on " " + std::string.
  std::string s = reliable ? "reliable" : "best_effort";
  s += ' ';
  s += to_string(durability);
  if (deadline_ns >= 0) {
    char deadline[48];
    std::snprintf(deadline, sizeof deadline, " deadline=%gms", deadline_ns / 1e6);
    s += deadline;
  }
  if (exclusive_ownership) s += " exclusive";
  if (keyed) s += " keyed";
  for (const auto& p : partitions) {
    s += " partition=";
    s += p;
  }
  return s;
}

class TopicGraph::Listener : public DomainParticipantListener {
 public:
  explicit Listener(TopicGraph& graph) : graph_(graph) {}

  void on_participant_discovery(DomainParticipant*, ParticipantDiscoveryInfo&& info) override {
    const std::string prefix = text_of(info.info.m_guid.guidPrefix);
    switch (info.status) {
      case ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT:
      case ParticipantDiscoveryInfo::CHANGED_QOS_PARTICIPANT:
        graph_.participant_seen(prefix, info.info.m_participantName.to_string());
        break;
      default:  // removed, dropped (lease expired), ignored
        graph_.participant_gone(prefix);
        break;
    }
  }

  void on_publisher_discovery(DomainParticipant*, WriterDiscoveryInfo&& info) override {
    if (info.status == WriterDiscoveryInfo::REMOVED_WRITER) {
      graph_.endpoint_gone(true, text_of(info.info.guid()));
      return;
    }
    EndpointInfo e = endpoint_of(info.info);
    e.type_max_serialized = info.info.typeMaxSerialized();
    graph_.endpoint_seen(true, std::move(e));
  }

  void on_subscriber_discovery(DomainParticipant*, ReaderDiscoveryInfo&& info) override {
    if (info.status == ReaderDiscoveryInfo::REMOVED_READER) {
      graph_.endpoint_gone(false, text_of(info.info.guid()));
      return;
    }
    graph_.endpoint_seen(false, endpoint_of(info.info));
  }

 private:
  TopicGraph& graph_;
};

TopicGraph::TopicGraph(runtime::ParticipantOptions options)
    : listener_(std::make_unique<Listener>(*this)) {
  // runtime::Participant takes no listener, and one attached after creation can miss the first
  // endpoints discovered. So the participant is created disabled (factory QoS), the listener
  // attached, then the participant enabled, which starts discovery.
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipantFactoryQos saved;
  factory->get_qos(saved);
  DomainParticipantFactoryQos disabled = saved;
  disabled.entity_factory().autoenable_created_entities = false;
  factory->set_qos(disabled);
  try {
    participant_ = std::make_unique<runtime::Participant>(std::move(options));
  } catch (...) {
    factory->set_qos(saved);
    throw;
  }
  factory->set_qos(saved);
  // Status mask none: this listener must not take over the readers' on_data_available (a
  // participant listener with data_on_readers would swallow every sample). Discovery callbacks
  // are not masked.
  participant_->dds()->set_listener(listener_.get(), StatusMask::none());
  if (participant_->dds()->enable() != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    throw runtime::DdsError("cannot enable the discovery participant");
  }
  std::lock_guard lock(mutex_);
  own_prefix_ = text_of(participant_->dds()->guid().guidPrefix);
}

TopicGraph::~TopicGraph() {
  if (participant_) participant_->dds()->set_listener(nullptr);
  participant_.reset();
}

void TopicGraph::participant_seen(const std::string& prefix, const std::string& name) {
  std::lock_guard lock(mutex_);
  participant_names_[prefix] = name;
  ++generation_;
  changed_.notify_all();
}

void TopicGraph::participant_gone(const std::string& prefix) {
  std::lock_guard lock(mutex_);
  participant_names_.erase(prefix);
  for (auto* endpoints : {&writers_, &readers_}) {
    std::erase_if(*endpoints, [&](const auto& kv) { return kv.second.participant_guid == prefix; });
  }
  ++generation_;
  changed_.notify_all();
}

void TopicGraph::endpoint_seen(bool writer, EndpointInfo info) {
  std::lock_guard lock(mutex_);
  auto& endpoints = writer ? writers_ : readers_;
  endpoints[info.guid] = std::move(info);
  ++generation_;
  changed_.notify_all();
}

void TopicGraph::endpoint_gone(bool writer, const std::string& guid) {
  std::lock_guard lock(mutex_);
  (writer ? writers_ : readers_).erase(guid);
  ++generation_;
  changed_.notify_all();
}

TopicInfo TopicGraph::build(const std::string& name) const {
  TopicInfo topic;
  topic.name = name;
  std::set<std::string> types;
  for (const auto* endpoints : {&writers_, &readers_}) {
    for (const auto& [guid, e] : *endpoints) {
      if (e.topic_name != name || e.participant_guid == own_prefix_) continue;
      EndpointInfo copy = e;
      if (auto it = participant_names_.find(e.participant_guid); it != participant_names_.end()) {
        copy.participant_name = it->second;
      }
      types.insert(e.type_name);
      if (topic.type_name.empty() || (endpoints == &writers_ && topic.writers.empty())) {
        topic.type_name = e.type_name;
      }
      (endpoints == &writers_ ? topic.writers : topic.readers).push_back(std::move(copy));
    }
  }
  topic.type_conflict = types.size() > 1;
  return topic;
}

std::vector<TopicInfo> TopicGraph::topics() const {
  std::lock_guard lock(mutex_);
  std::set<std::string> names;
  for (const auto* endpoints : {&writers_, &readers_}) {
    for (const auto& [guid, e] : *endpoints) {
      if (e.participant_guid != own_prefix_) names.insert(e.topic_name);
    }
  }
  std::vector<TopicInfo> out;
  for (const auto& n : names) out.push_back(build(n));
  return out;
}

std::optional<TopicInfo> TopicGraph::topic(const std::string& name) const {
  std::lock_guard lock(mutex_);
  TopicInfo t = build(name);
  if (t.writers.empty() && t.readers.empty()) return std::nullopt;
  return t;
}

std::optional<TopicInfo> TopicGraph::wait_for_writer(const std::string& name,
                                                     std::chrono::milliseconds timeout,
                                                     const std::function<bool()>& stop) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  std::unique_lock lock(mutex_);
  while (true) {
    TopicInfo t = build(name);
    if (!t.writers.empty()) return t;
    if (stop && stop()) return std::nullopt;
    auto wake = std::chrono::steady_clock::now() + std::chrono::milliseconds(50);
    if (timeout.count() > 0) {
      if (std::chrono::steady_clock::now() >= until) return std::nullopt;
      wake = std::min(wake, until);
    }
    changed_.wait_until(lock, wake);
  }
}

uint64_t TopicGraph::generation() const {
  std::lock_guard lock(mutex_);
  return generation_;
}

uint64_t TopicGraph::wait_for_change(uint64_t seen, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return generation_ != seen; });
  return generation_;
}

}  // namespace vigor::dds_raw
