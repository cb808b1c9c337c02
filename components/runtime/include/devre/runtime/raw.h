#pragma once
// Topics handled as bytes: a TopicDataType registered under a topic's IDL type name whose
// samples are the serialized payload itself (encapsulation header included). Readers of this
// type match writers of the generated type, because matching is by type name. Used by tools
// that treat every topic alike: echo, record, replay, the web bridge.

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace devre {

struct RawSample {
  std::vector<std::uint8_t> bytes;  // serialized payload, 4-byte encapsulation header first
};

class RawPubSubType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  // `max_size` bounds the payload preallocated per sample; larger samples reallocate.
  explicit RawPubSubType(const std::string& type_name, std::uint32_t max_size = 64 * 1024);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

}  // namespace devre
