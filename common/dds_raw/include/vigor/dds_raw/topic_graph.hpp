#pragma once
// What is on the DDS domain, learnt from discovery: every topic with its type name, its writers
// and readers, their QoS and the names of their participants. For `vigor topic list`, and for the
// recorder, which follows it to subscribe to topics as they appear.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vigor/runtime/participant.hpp"

namespace vigor::dds_raw {

enum class Durability { kVolatile, kTransientLocal, kTransient, kPersistent };
std::string to_string(Durability d);

struct EndpointInfo {
  std::string guid;              // "01.0f.a3...|0.0.1.3"
  std::string participant_guid;  // the GUID prefix the endpoint shares with its participant
  std::string participant_name;  // empty if the participant was not (yet) discovered
  std::string topic_name;
  std::string type_name;
  bool keyed = false;
  bool reliable = true;
  Durability durability = Durability::kVolatile;
  bool exclusive_ownership = false;
  int64_t deadline_ns = -1;  // -1: infinite
  std::vector<std::string> partitions;
  uint32_t type_max_serialized = 0;  // as the endpoint announces it (writers), bytes

  // "reliable transient_local deadline=10ms", for `topic list -v`.
  std::string qos_summary() const;
};

struct TopicInfo {
  std::string name;
  std::string type_name;       // of its writers (of its readers if it has none)
  bool type_conflict = false;  // endpoints disagree on the type name
  std::vector<EndpointInfo> writers;
  std::vector<EndpointInfo> readers;
};

// Owns a participant whose listener is attached before it starts discovery, so no endpoint is
// missed. Its own endpoints are not listed. Thread-safe; discovery runs on Fast DDS threads.
class TopicGraph {
 public:
  explicit TopicGraph(runtime::ParticipantOptions options);
  ~TopicGraph();
  TopicGraph(const TopicGraph&) = delete;
  TopicGraph& operator=(const TopicGraph&) = delete;

  // The participant to create raw readers and writers on.
  runtime::Participant& participant() { return *participant_; }

  std::vector<TopicInfo> topics() const;  // sorted by name
  std::optional<TopicInfo> topic(const std::string& name) const;

  // Waits until `name` has at least one writer; nullopt when `timeout` passes first (a zero
  // timeout waits forever) or `stop()` returns true (polled every 50 ms).
  std::optional<TopicInfo> wait_for_writer(const std::string& name,
                                           std::chrono::milliseconds timeout,
                                           const std::function<bool()>& stop = {}) const;

  // Bumped on every discovery event; wait_for_change blocks until it differs from `seen` or
  // `timeout` passes, and returns the current value (for a recorder following new topics).
  uint64_t generation() const;
  uint64_t wait_for_change(uint64_t seen, std::chrono::milliseconds timeout) const;

 private:
  class Listener;
  friend class Listener;

  void participant_seen(const std::string& prefix, const std::string& name);
  void participant_gone(const std::string& prefix);
  void endpoint_seen(bool writer, EndpointInfo info);
  void endpoint_gone(bool writer, const std::string& guid);
  TopicInfo build(const std::string& name) const;  // mutex_ held

  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  uint64_t generation_ = 0;
  std::string own_prefix_;
  std::map<std::string, std::string> participant_names_;  // GUID prefix → name
  std::map<std::string, EndpointInfo> writers_;           // GUID → endpoint
  std::map<std::string, EndpointInfo> readers_;
  std::unique_ptr<Listener> listener_;
  std::unique_ptr<runtime::Participant> participant_;  // last: gone before the listener
};

}  // namespace vigor::dds_raw
