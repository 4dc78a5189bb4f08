#pragma once
// The QoS of a recorded topic's writers, kept as MCAP channel metadata so the player can offer
// the same: keys "reliability" (reliable|best_effort), "durability" (volatile|transient_local|
// transient|persistent), "ownership" (shared|exclusive), "deadline_ns" (-1: infinite), "keyed"
// (true|false), "writers" (how many were seen when the recorder subscribed), "dds_type" (the
// DDS type name, also the schema name when the IDL is known).
#include <string>
#include <vigor/mcap/records.hpp>

#include "vigor/dds_raw/topic_graph.hpp"

namespace vigor::recorder {

// One QoS that every reader of the original writers accepts: reliable and transient local if any
// writer was, the shortest deadline, the first writer's ownership.
mcap::KeyValueMap qos_metadata(const dds_raw::TopicInfo& topic);

// The endpoint a RawPublisher should imitate (dds_raw::writer_qos_like). Missing keys keep the
// defaults (reliable, volatile); a bad value throws std::runtime_error naming `origin` and key.
dds_raw::EndpointInfo endpoint_from_metadata(const mcap::KeyValueMap& metadata,
                                         const std::string& topic_name,
                                         const std::string& type_name, const std::string& origin);

}  // namespace vigor::recorder
