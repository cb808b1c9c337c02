// What every writer is whatever its samples' type (writer.h): the creation of its DDS writer and
// what it asks of it, and the typed samples serialized again for the tools that take bytes.

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "devre/runtime/bus.h"
#include "devre/runtime/security.h"

namespace devre {

std::shared_ptr<WriterSeq> Participant::open_writer(const TopicInfo& info, TypeFactory make_type,
                                                    const std::string& source_id, bool tracked) {
  auto* t = topic(info, eprosima::fastdds::dds::TypeSupport(make_type()));
  const std::uint64_t refused = security::refusals().count;
  auto* w = publisher_->create_datawriter(t, writer_qos(info));
  if (w == nullptr) {
    throw BusError(creation_failed(
        "cannot create writer for " + std::string(info.name) + " with profile " + std::string(info.profile), refused));
  }
  return track_writer(info, source_id, tracked, w);
}

namespace detail {

bool write(eprosima::fastdds::dds::DataWriter* writer, void* sample) { return writer->write(sample); }

std::size_t matched_readers(eprosima::fastdds::dds::DataWriter* writer) {
  eprosima::fastdds::dds::PublicationMatchedStatus status;
  writer->get_publication_matched_status(status);
  return static_cast<std::size_t>(status.current_count);
}

bool wait_acknowledged(eprosima::fastdds::dds::DataWriter* writer, std::chrono::milliseconds timeout) {
  const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(timeout.count() / 1000),
                                         static_cast<std::uint32_t>((timeout.count() % 1000) * 1000000));
  return writer->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK;
}

TypedToRaw::TypedToRaw(TypeFactory make_type) : type_(make_type()) {}

TypedToRaw::~TypedToRaw() = default;

bool TypedToRaw::convert(void* sample, RawSample& raw) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type_->getSerializedSizeProvider(sample)());
  if (!type_->serialize(sample, &payload)) return false;
  raw.bytes.assign(payload.data, payload.data + payload.length);
  raw.header_.parse(raw.bytes);
  raw.received = std::chrono::steady_clock::now();
  return true;
}

}  // namespace detail

}  // namespace devre
