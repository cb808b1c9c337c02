#pragma once
// Topics handled as bytes: a TopicDataType registered under a topic's IDL type name whose
// samples are the serialized payload itself (encapsulation header included; the type:
// raw_type.h). Readers of this type match writers of the generated type, because matching is by
// type name. Used by tools that treat every topic alike: echo, record, replay, the web bridge.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace devre {

// The common header of a serialized sample, read from its bytes (every DEVRE type starts with
// common::Header): lockstep marks and the (stamp, source, sequence) order work on raw readers
// too. Zero and empty when the bytes are too short or big endian.
struct RawHeader {
  std::int64_t stamp_ns_ = 0;
  std::uint64_t seq_ = 0;
  std::int32_t source_ = 0;
  std::string source_id_;
  std::int64_t origin_ns_ = 0;
  std::int64_t stamp_ns() const { return stamp_ns_; }
  std::int64_t origin_ns() const { return origin_ns_; }
  std::uint64_t seq() const { return seq_; }
  std::int32_t source() const { return source_; }
  const std::string& source_id() const { return source_id_; }
  // Parses the header of `bytes`; false (and the fields left zero) if it is not there.
  bool parse(const std::vector<std::uint8_t>& bytes);
};

// Byte offset of header.source in a little-endian serialized sample (encapsulation included).
inline constexpr std::size_t kRawSourceOffset = 4 + 8 + 8;
// Byte offset of header.origin_ns in a little-endian serialized sample (encapsulation included),
// after header.source_id's characters; 0 when the bytes do not hold it (too short, big endian).
std::size_t raw_origin_offset(const std::vector<std::uint8_t>& bytes);

struct RawSample {
  std::vector<std::uint8_t> bytes;  // serialized payload, 4-byte encapsulation header first
  RawHeader header_;
  // Filled by the reader: the writer's DDS source timestamp (Unix ns) and when it arrived here.
  std::int64_t source_timestamp_ns = 0;
  std::chrono::steady_clock::time_point received{};
  // In lockstep, the scenario time at which it arrived: within one process, the tick it was
  // written at (delivery happens inside write()). -1 otherwise.
  std::int64_t received_tick_ns = -1;
  const RawHeader& header() const { return header_; }
};

}  // namespace devre
