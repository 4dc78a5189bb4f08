#include "vigor/recorder/qos_metadata.hpp"

#include <algorithm>
#include <stdexcept>

namespace vigor::recorder {

mcap::KeyValueMap qos_metadata(const dds_raw::TopicInfo& topic) {
  bool reliable = false;
  bool keyed = false;
  dds_raw::Durability durability = dds_raw::Durability::kVolatile;
  int64_t deadline_ns = -1;
  for (const auto& w : topic.writers) {
    reliable = reliable || w.reliable;
    keyed = keyed || w.keyed;
    durability = std::max(durability, w.durability);
    if (w.deadline_ns >= 0) {
      deadline_ns = deadline_ns < 0 ? w.deadline_ns : std::min(deadline_ns, w.deadline_ns);
    }
  }
  if (topic.writers.empty()) reliable = true;
  const bool exclusive = !topic.writers.empty() && topic.writers.front().exclusive_ownership;
  return {
      {"reliability", reliable ? "reliable" : "best_effort"},
      {"durability", dds_raw::to_string(durability)},
      {"ownership", exclusive ? "exclusive" : "shared"},
      {"deadline_ns", std::to_string(deadline_ns)},
      {"keyed", keyed ? "true" : "false"},
      {"writers", std::to_string(topic.writers.size())},
      {"dds_type", topic.type_name},
  };
}

dds_raw::EndpointInfo endpoint_from_metadata(const mcap::KeyValueMap& metadata,
                                         const std::string& topic_name,
                                         const std::string& type_name, const std::string& origin) {
  dds_raw::EndpointInfo e;
  e.topic_name = topic_name;
  e.type_name = type_name;
  const auto bad = [&](const std::string& key, const std::string& value, const char* expected) {
    return std::runtime_error(origin + ": channel '" + topic_name + "' metadata " + key + "='" +
                              value + "', expected " + expected);
  };
  const auto get = [&](const char* key) -> const std::string* {
    auto it = metadata.find(key);
    return it == metadata.end() ? nullptr : &it->second;
  };
  if (const auto* v = get("reliability")) {
    if (*v != "reliable" && *v != "best_effort") throw bad("reliability", *v, "reliable|best_effort");
    e.reliable = *v == "reliable";
  }
  if (const auto* v = get("durability")) {
    bool known = false;
    for (auto d : {dds_raw::Durability::kVolatile, dds_raw::Durability::kTransientLocal,
                   dds_raw::Durability::kTransient, dds_raw::Durability::kPersistent}) {
      if (dds_raw::to_string(d) == *v) {
        e.durability = d;
        known = true;
      }
    }
    if (!known) throw bad("durability", *v, "volatile|transient_local|transient|persistent");
  }
  if (const auto* v = get("ownership")) {
    if (*v != "shared" && *v != "exclusive") throw bad("ownership", *v, "shared|exclusive");
    e.exclusive_ownership = *v == "exclusive";
  }
  if (const auto* v = get("deadline_ns")) {
    try {
      size_t used = 0;
      e.deadline_ns = std::stoll(*v, &used);
      if (used != v->size()) throw std::invalid_argument(*v);
    } catch (const std::logic_error&) {
      throw bad("deadline_ns", *v, "an integer number of nanoseconds (-1: infinite)");
    }
  }
  if (const auto* v = get("keyed")) {
    if (*v != "true" && *v != "false") throw bad("keyed", *v, "true|false");
    e.keyed = *v == "true";
  }
  return e;
}

}  // namespace vigor::recorder
