#include "vigor/runtime/participant.hpp"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/qos/PublisherQos.hpp>
#include <fastdds/dds/subscriber/qos/SubscriberQos.hpp>
#include <fastdds/dds/topic/qos/TopicQos.hpp>
#include <filesystem>
#include <set>

#ifndef VIGOR_DEFAULT_PROFILES
#define VIGOR_DEFAULT_PROFILES ""
#endif

namespace vigor::runtime {

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

int resolve_domain_id(int requested) {
  int id = requested;
  if (id < 0) {
    const char* env = std::getenv("VIGOR_DOMAIN_ID");
    if (env && *env) {
      char* end = nullptr;
      const long v = std::strtol(env, &end, 10);
      if (*end != '\0') throw DdsError(std::string("VIGOR_DOMAIN_ID: not an integer: ") + env);
      id = static_cast<int>(v);
    } else {
      id = 0;
    }
  }
  if (id < 0 || id > 232) {
    throw DdsError("domain id " + std::to_string(id) + " out of range: expected 0..232");
  }
  return id;
}

std::string resolve_profiles_file(const std::string& requested) {
  std::string path = requested;
  if (path.empty()) {
    const char* env = std::getenv("VIGOR_DDS_PROFILES");
    path = (env && *env) ? env : VIGOR_DEFAULT_PROFILES;
  }
  if (path.empty()) return path;
  if (!std::filesystem::exists(path)) {
    throw DdsError("Fast DDS profiles file '" + path + "' does not exist (set --dds-profiles or "
                   "VIGOR_DDS_PROFILES)");
  }
  return path;
}

namespace {
// Fast DDS loads a profiles file once per process; loading it twice logs a warning per profile.
void load_profiles_once(const std::string& path) {
  static std::mutex mutex;
  static std::set<std::string> loaded;
  std::lock_guard lock(mutex);
  if (path.empty() || loaded.count(path)) return;
  if (DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError("Fast DDS profiles file '" + path + "' could not be parsed");
  }
  loaded.insert(path);
}
// ROS_DISCOVERY_SERVER ("ip:port;ip:port", a server's place in the list its id, as `fastdds
// discovery -i`): the participant is a client of those servers. Fast DDS 2.9 reads the variable
// itself only for a participant made with the default QoS, never for one from a profile, so it
// is applied here, to every participant, whatever its profile.
void apply_discovery_server(DomainParticipantQos& qos) {
  const char* env = std::getenv("ROS_DISCOVERY_SERVER");
  if (!env || !*env) return;
  eprosima::fastdds::rtps::RemoteServerList_t servers;
  if (!eprosima::fastdds::rtps::load_environment_server_info(servers) || servers.empty()) {
    throw DdsError(std::string("ROS_DISCOVERY_SERVER '") + env +
                   "': expected ip:port (default port 11811), several separated by ';'");
  }
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  discovery.discoveryProtocol = eprosima::fastrtps::rtps::DiscoveryProtocol_t::CLIENT;
  discovery.m_DiscoveryServers = servers;
  spdlog::debug("discovery through the server(s) {}", env);
}

}  // namespace

Participant::Participant(ParticipantOptions options)
    : name_(options.name), domain_id_(resolve_domain_id(options.domain_id)) {
  const std::string profiles = resolve_profiles_file(options.profiles_file);
  auto* factory = DomainParticipantFactory::get_instance();
  DomainParticipantQos qos = PARTICIPANT_QOS_DEFAULT;
  if (!profiles.empty()) {
    load_profiles_once(profiles);
    if (factory->get_participant_qos_from_profile(options.profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("profile '" + options.profile + "' not found in '" + profiles + "'");
    }
  }
  qos.name(name_);
  apply_discovery_server(qos);
  participant_ = factory->create_participant(domain_id_, qos);
  if (!participant_) {
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(domain_id_));
  }
  publisher_ = participant_->create_publisher(PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  if (!publisher_ || !subscriber_) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError("cannot create the DDS publisher/subscriber");
  }
  spdlog::debug("participant '{}' on domain {} (profiles: {})", name_, domain_id_,
                profiles.empty() ? "built-in defaults" : profiles);
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

Topic* Participant::topic(const std::string& name, TypeSupport type) {
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty()) {
    if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError("cannot register type " + type_name);
    }
  }
  Topic* topic = participant_->create_topic(name, type_name, TOPIC_QOS_DEFAULT);
  if (!topic) throw DdsError("cannot create topic '" + name + "' of type " + type_name);
  topics_[name] = topic;
  return topic;
}

}  // namespace vigor::runtime
