#include "vigor/dds_raw/raw_type.hpp"

#include <cstring>

namespace vigor::dds_raw {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

RawTopicDataType::RawTopicDataType(const std::string& type_name, bool keyed) {
  setName(type_name.c_str());
  // Only a hint for preallocated pools: readers and writers made for raw samples use dynamic
  // payload memory, sized per sample.
  m_typeSize = 64 * 1024;
  m_isGetKeyDefined = keyed;
  // No TypeObject: our generated types carry none either, so matching is by type name.
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RawTopicDataType::serialize(void* data, SerializedPayload_t* payload) {
  const auto& bytes = static_cast<RawSample*>(data)->payload;
  if (bytes.size() < 4 || bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, bytes.data(), bytes.size());
  payload->length = static_cast<uint32_t>(bytes.size());
  // The encapsulation identifier, as the generated code sets it (CDR_LE = 0x0001).
  payload->encapsulation = static_cast<uint16_t>((bytes[0] << 8) | bytes[1]);
  return true;
}

bool RawTopicDataType::deserialize(SerializedPayload_t* payload, void* data) {
  auto& bytes = static_cast<RawSample*>(data)->payload;
  bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawTopicDataType::getSerializedSizeProvider(void* data) {
  return [data]() { return static_cast<uint32_t>(static_cast<RawSample*>(data)->payload.size()); };
}

void* RawTopicDataType::createData() { return new RawSample(); }

void RawTopicDataType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawTopicDataType::getKey(void*, InstanceHandle_t*, bool) { return false; }

bool is_raw(const eprosima::fastdds::dds::TopicDataType* type) {
  return dynamic_cast<const RawTopicDataType*>(type) != nullptr;
}

}  // namespace vigor::dds_raw
