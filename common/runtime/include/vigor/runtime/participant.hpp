#pragma once
// One DDS participant per process with one publisher and one subscriber, the project's one RAII
// layer over DDS: creation order, null checks and teardown (delete_contained_entities) in one
// place.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

#include "vigor/runtime/input_log.hpp"

namespace vigor::runtime {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ParticipantOptions {
  std::string name = "vigor";  // participant name: the component instance, seen by `topic list`
  int domain_id = -1;          // -1: $VIGOR_DOMAIN_ID, else 0
  // Fast DDS XML profiles file; empty: $VIGOR_DDS_PROFILES, else deploy/dds/one-host.xml.
  std::string profiles_file;
  std::string profile = "vigor_participant";  // participant profile name in that file
};

class Participant {
 public:
  explicit Participant(ParticipantOptions options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic of that name, created on first use with the type support `type` (registered once).
  eprosima::fastdds::dds::Topic* topic(const std::string& name,
                                       eprosima::fastdds::dds::TypeSupport type);
  eprosima::fastdds::dds::DomainParticipant* dds() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  int domain_id() const { return domain_id_; }
  const std::string& name() const { return name_; }
  // What this process's readers (and its sockets, where a component counts them) have heard.
  InputLog& inputs() { return inputs_; }

 private:
  InputLog inputs_;
  std::string name_;
  int domain_id_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

// Resolves the domain id: explicit >= 0, else $VIGOR_DOMAIN_ID, else 0 (range-checked 0..232).
int resolve_domain_id(int requested);
// Resolves the profiles file as ParticipantOptions describes; throws if it does not exist.
std::string resolve_profiles_file(const std::string& requested);

}  // namespace vigor::runtime
