#pragma once
// The DDS side of a component: one Participant per component, typed writers and readers created
// from the QoS profiles named by the topic declarations (topics.h).
//
// A reader's listener only moves samples into a bounded inbox, and the component takes them in its
// own step. The one exception is a data-triggered component in real time (`step: data`): a
// driving sample steps it at once in the thread that delivered it, when it is not stepping already
// (host.h). take() hands over only
// samples that pass validation (validate.h, and a stamp not ahead of the scenario clock); the
// others are counted per topic and reason and go nowhere.
//
// Lockstep (the protocol: host.h and docs/ARCHITECTURE.md): a participant in lockstep mode
// creates every endpoint reliable and keep-all (no sample lost, no deadline or liveliness in wall
// time), counts each writer's sequence number (its mark), and each take() hands over only the
// samples written before the tick being stepped (at most the tick's marks), in a fixed order
// (stamp, source, sequence): the same inputs at the same scenario time on every run, whatever the
// threads and processes do.
//
// participant.h: the Participant; writer.h: Writer<T>; reader.h: Reader<T> and its inbox. This
// header joins them with the participant's typed factories.

#include "devre/runtime/participant.h"
#include "devre/runtime/reader.h"
#include "devre/runtime/writer.h"

namespace devre {

template <typename T, typename P>
Writer<T> Participant::writer(const Topic<T, P>& declared, WriterIdentity identity, bool tracked) {
  const Topic<T, P> topic_decl{scoped(declared.info)};
  auto* t = topic(topic_decl.info, eprosima::fastdds::dds::TypeSupport(new P()));
  const std::uint64_t refused = security::refusals().count;
  auto* w = publisher_->create_datawriter(t, writer_qos(topic_decl.info));
  if (w == nullptr) {
    throw BusError(creation_failed("cannot create writer for " + std::string(topic_decl.info.name) + " with profile " +
                                       std::string(topic_decl.info.profile),
                                   refused));
  }
  auto seq = track_writer(topic_decl.info, identity.source_id, tracked, w);
  return Writer<T>(*this, std::move(identity), std::move(seq));
}

template <typename T, typename P>
Reader<T> Participant::reader(const Topic<T, P>& declared, std::size_t capacity, Wakeup* wakeup) {
  const TopicInfo info = scoped(declared.info);
  // In lockstep nothing may be dropped while a tick's samples wait to be taken.
  if (lockstep_) capacity = std::max<std::size_t>(capacity, 1 << 16);
  auto inbox = std::make_unique<detail::Inbox<T>>(std::string(info.name), capacity, counters_, wakeup);
  open_reader(info, eprosima::fastdds::dds::TypeSupport(new P()), *inbox, /*raw=*/false);
  return Reader<T>(*this, std::move(inbox));
}

// Reads a topic that this participant uses typed and hands its samples over serialized again
// (plain CDR, as on the wire), for the tools that take every topic as bytes (the recorder, the
// web bridge) on a participant that already has the type typed (its host's heartbeats, its own
// commands): one participant registers a type one way only.
template <typename T, typename P>
std::function<std::vector<RawSample>()> typed_as_raw(Participant& bus, const Topic<T, P>& topic,
                                                     std::size_t capacity = 4096, Wakeup* wakeup = nullptr) {
  auto reader = std::make_shared<Reader<T>>(bus.reader(topic, capacity, wakeup));
  // Made once: a generated type support computes the type's bound in its constructor, which for
  // system::Health (a sequence of device links) cost more than the serialisation of a poll.
  auto type = std::make_shared<P>();
  return [reader, type] {
    std::vector<RawSample> out;
    for (auto& s : reader->take()) {
      eprosima::fastrtps::rtps::SerializedPayload_t payload(type->getSerializedSizeProvider(&s)());
      if (!type->serialize(&s, &payload)) continue;
      RawSample raw;
      raw.bytes.assign(payload.data, payload.data + payload.length);
      raw.header_.parse(raw.bytes);
      raw.received = std::chrono::steady_clock::now();
      out.push_back(std::move(raw));
    }
    return out;
  };
}

}  // namespace devre
