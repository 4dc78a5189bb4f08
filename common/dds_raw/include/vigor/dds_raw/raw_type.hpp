#pragma once
// A Fast DDS type support that carries the serialized payload as it is, under any type name: a
// reader made with it receives the bytes of a type it was not compiled against (topic echo,
// recorder), a writer made with it republishes recorded bytes unchanged (player).
//
// The bytes include the 4-byte encapsulation header (00 01 = CDR little endian), as in an MCAP
// `cdr` message. Received payloads may carry up to 3 bytes of RTPS padding after the data when
// they came through a transport (not through data sharing); CDR decoders ignore them.
#include <cstdint>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <string>
#include <vector>

namespace vigor::dds_raw {

struct RawSample {
  std::vector<uint8_t> payload;
};

class RawTopicDataType : public eprosima::fastdds::dds::TopicDataType {
 public:
  // `type_name`: the name writers and readers match on ("vigor::msg::Image"). `keyed`: the topic
  // kind must equal the remote endpoints' (a keyed writer never matches an unkeyed reader);
  // keyed topics can be read (instances come from the writer's key hash) but a raw writer
  // cannot compute keys, so it publishes every sample under one instance.
  explicit RawTopicDataType(const std::string& type_name, bool keyed = false);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override;
};

// True if `type` is a RawTopicDataType (a participant must not mix raw and typed support for
// one type name: the other side's samples would be misread).
bool is_raw(const eprosima::fastdds::dds::TopicDataType* type);

}  // namespace vigor::dds_raw
