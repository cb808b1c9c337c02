#include "devre/runtime/raw_type.h"

#include <cstring>

namespace devre {

RawPubSubType::RawPubSubType(const std::string& type_name, std::uint32_t max_size) {
  setName(type_name.c_str());
  m_typeSize = max_size;
  m_isGetKeyDefined = false;
}

bool RawPubSubType::serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  const auto& bytes = static_cast<RawSample*>(data)->bytes;
  if (bytes.size() > payload->max_size) payload->reserve(static_cast<std::uint32_t>(bytes.size()));
  if (bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, bytes.data(), bytes.size());
  payload->length = static_cast<std::uint32_t>(bytes.size());
  payload->encapsulation = bytes.size() >= 2 && bytes[1] == 0 ? 0 : 1;  // CDR_BE : CDR_LE
  return true;
}

bool RawPubSubType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) {
  auto* sample = static_cast<RawSample*>(data);
  sample->bytes.assign(payload->data, payload->data + payload->length);
  sample->header_.parse(sample->bytes);
  return true;
}

std::size_t raw_origin_offset(const std::vector<std::uint8_t>& bytes) {
  constexpr std::size_t kBody = 4;
  if (bytes.size() < kBody + 24 || bytes[0] != 0 || bytes[1] != 1) return 0;
  std::uint64_t len = 0;
  for (int i = 0; i < 4; ++i) len |= static_cast<std::uint64_t>(bytes[kBody + 20 + i]) << (8 * i);
  // origin_ns (int64) follows the string, aligned to 8 from the body's start.
  const std::size_t at = kBody + (24 + len + 7) / 8 * 8;
  return len > 0 && at + 8 <= bytes.size() ? at : 0;
}

bool RawHeader::parse(const std::vector<std::uint8_t>& bytes) {
  *this = RawHeader{};
  // Encapsulation CDR_LE (00 01), then stamp (int64 at 0), seq (uint64 at 8), source (enum, 32
  // bits at 16), source_id (uint32 length at 20 counting its terminating NUL, characters at 24),
  // origin_ns (int64, aligned).
  constexpr std::size_t kBody = 4;
  if (bytes.size() < kBody + 24 || bytes[0] != 0 || bytes[1] != 1) return false;
  auto le = [&](std::size_t at, int n) {
    std::uint64_t v = 0;
    for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(bytes[kBody + at + i]) << (8 * i);
    return v;
  };
  const std::uint64_t len = le(20, 4);
  if (len == 0 || kBody + 24 + len > bytes.size()) return false;
  stamp_ns_ = static_cast<std::int64_t>(le(0, 8));
  seq_ = le(8, 8);
  source_ = static_cast<std::int32_t>(le(16, 4));
  source_id_.assign(reinterpret_cast<const char*>(bytes.data() + kBody + 24), len - 1);
  if (const std::size_t at = raw_origin_offset(bytes); at != 0) origin_ns_ = static_cast<std::int64_t>(le(at - kBody, 8));
  return true;
}

std::function<std::uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  return [data] { return static_cast<std::uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
}

void* RawPubSubType::createData() { return new RawSample(); }
void RawPubSubType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawPubSubType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace devre
