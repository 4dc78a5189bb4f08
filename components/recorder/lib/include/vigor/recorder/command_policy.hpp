#pragma once
// What `vigor play` must never republish by accident: motion commands for a real robot.
#include <string>
#include <vector>

#include "vigor/dds_raw/topic_graph.hpp"

namespace vigor::recorder {

inline constexpr const char* kScrewTopic = "robot/cmd_screw";
inline constexpr const char* kOperatorCommandTopic = "operator/command";
inline constexpr const char* kGatewayParticipant = "robot_gateway";

// A velocity screw or operator command, by topic name or by type.
bool is_robot_command(const std::string& topic_name, const std::string& type_name);

// The readers of a command topic (robot/cmd_screw, operator/command, or any topic of their
// types) that belong to a participant named robot_gateway*: a live gateway that would move the
// robot. Empty: none seen.
std::vector<dds_raw::EndpointInfo> live_gateway_readers(const std::vector<dds_raw::TopicInfo>& topics);

}  // namespace vigor::recorder
