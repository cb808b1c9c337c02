#pragma once
// The middleware's type of raw samples (raw.h): a TopicDataType under a topic's IDL type name whose
// samples are the serialized payload itself. Apart from raw.h so that what names RawSample does
// not compile Fast DDS's TopicDataType.

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstdint>
#include <functional>
#include <string>

#include "devre/runtime/raw.h"

namespace devre {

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
