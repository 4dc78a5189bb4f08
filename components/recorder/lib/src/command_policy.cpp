#include "vigor/recorder/command_policy.hpp"

namespace vigor::recorder {

namespace {
constexpr const char* kScrewType = "vigor::msg::VelocityScrew";
constexpr const char* kOperatorCommandType = "vigor::msg::OperatorCommand";
}  // namespace

bool is_robot_command(const std::string& topic_name, const std::string& type_name) {
  return topic_name == kScrewTopic || topic_name == kOperatorCommandTopic ||
         type_name == kScrewType || type_name == kOperatorCommandType;
}

std::vector<dds_raw::EndpointInfo> live_gateway_readers(const std::vector<dds_raw::TopicInfo>& topics) {
  std::vector<dds_raw::EndpointInfo> found;
  for (const auto& topic : topics) {
    if (!is_robot_command(topic.name, topic.type_name)) continue;
    for (const auto& reader : topic.readers) {
      // Instances may carry a suffix ("robot_gateway_left").
      if (reader.participant_name.rfind(kGatewayParticipant, 0) == 0) found.push_back(reader);
    }
  }
  return found;
}

}  // namespace vigor::recorder
