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

template <typename T>
Writer<T> Participant::writer(const Topic<T>& declared, WriterIdentity identity, bool tracked) {
  auto seq = open_writer(scoped(declared.info), declared.make_type, identity.source_id, tracked);
  return Writer<T>(*this, std::move(identity), std::move(seq));
}

template <typename T>
Reader<T> Participant::reader(const Topic<T>& declared, std::size_t capacity, Wakeup* wakeup) {
  const TopicInfo info = scoped(declared.info);
  // In lockstep nothing may be dropped while a tick's samples wait to be taken.
  if (lockstep_) capacity = std::max<std::size_t>(capacity, 1 << 16);
  auto inbox = std::make_unique<detail::Inbox<T>>(std::string(info.name), capacity, counters_, wakeup);
  open_reader(info, declared.make_type(), *inbox, /*raw=*/false);
  return Reader<T>(*this, std::move(inbox));
}

namespace detail {
// A generated type's samples serialized again as plain CDR (typed_as_raw), compiled once
// (src/writer.cc). Its type support is made once: a generated one computes the type's bound in its
// constructor, which for system::Health (a sequence of device links) cost more than the
// serialisation of a poll.
class TypedToRaw {
 public:
  explicit TypedToRaw(TypeFactory make_type);
  ~TypedToRaw();
  // `sample` (an object of the type) serialized, with its header parsed; false if it does not
  // serialize.
  bool convert(void* sample, RawSample& raw);

 private:
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type_;
};
}  // namespace detail

// Reads a topic that this participant uses typed and hands its samples over serialized again
// (plain CDR, as on the wire), for the tools that take every topic as bytes (the recorder, the
// web bridge) on a participant that already has the type typed (its host's heartbeats, its own
// commands): one participant registers a type one way only.
template <typename T>
std::function<std::vector<RawSample>()> typed_as_raw(Participant& bus, const Topic<T>& topic,
                                                     std::size_t capacity = 4096, Wakeup* wakeup = nullptr) {
  auto reader = std::make_shared<Reader<T>>(bus.reader(topic, capacity, wakeup));
  auto to_raw = std::make_shared<detail::TypedToRaw>(topic.make_type);
  return [reader, to_raw] {
    std::vector<RawSample> out;
    for (auto& s : reader->take()) {
      RawSample raw;
      if (to_raw->convert(&s, raw)) out.push_back(std::move(raw));
    }
    return out;
  };
}

}  // namespace devre
