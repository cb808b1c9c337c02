#pragma once
// A typed writer (bus.h has the whole picture): it stamps every sample's header.

#include <chrono>

#include "devre/runtime/participant.h"

namespace devre {

namespace detail {
// What a Writer<T> asks of its DDS writer whatever T, compiled once (src/bus.cc).
bool write(eprosima::fastdds::dds::DataWriter* writer, void* sample);
std::size_t matched_readers(eprosima::fastdds::dds::DataWriter* writer);
bool wait_acknowledged(eprosima::fastdds::dds::DataWriter* writer, std::chrono::milliseconds timeout);
}  // namespace detail

template <typename T>
class Writer {
 public:
  Writer() = default;
  Writer(Participant& participant, WriterIdentity identity, std::shared_ptr<WriterSeq> seq)
      : participant_(&participant), identity_(std::move(identity)), seq_(std::move(seq)) {}
  ~Writer() { reset(); }
  Writer(Writer&& other) noexcept { *this = std::move(other); }
  Writer& operator=(Writer&& other) noexcept {
    if (this != &other) {
      reset();
      participant_ = other.participant_;
      identity_ = std::move(other.identity_);
      seq_ = std::move(other.seq_);
    }
    return *this;
  }

  explicit operator bool() const { return seq_ != nullptr; }

  // Stamps the header with the clock's time now and writes. Returns false if DDS refused it.
  bool write(T& sample) { return write_stamped(sample, participant_->clock().now_ns()); }
  // Same with an explicit stamp (a measurement taken earlier, a simulation step time).
  bool write_stamped(T& sample, std::int64_t stamp_ns) {
    common::Header& h = sample.header();
    const std::uint64_t seq = seq_->seq.load(std::memory_order_relaxed) + 1;
    h.stamp_ns(stamp_ns);
    h.seq(seq);
    h.source(identity_.source);
    h.source_id(identity_.source_id);
    h.origin_ns(seq_->tracked ? participant_->drive().on_write(stamp_ns) : stamp_ns);
    const bool ok = detail::write(seq_->dds.load(std::memory_order_acquire), &sample);
    if (ok) {
      seq_->seq.store(seq, std::memory_order_release);  // the mark moves only past a written sample
      participant_->counters().samples_out.fetch_add(1, std::memory_order_relaxed);
    }
    return ok;
  }
  void set_source(common::Source source) { identity_.source = source; }
  common::Source source() const { return identity_.source; }
  std::uint64_t written() const { return seq_ ? seq_->seq.load() : 0; }
  // Waits until every matched reliable reader has acknowledged what was written.
  bool wait_acknowledged(std::chrono::milliseconds timeout);
  eprosima::fastdds::dds::DataWriter* dds() { return seq_ ? seq_->dds.load() : nullptr; }
  // Number of matched readers (discovery is asynchronous).
  std::size_t matched() const;

  void reset() {
    if (seq_ != nullptr && !seq_->released.load()) participant_->forget_writer(seq_);
    seq_.reset();
  }

 private:
  Participant* participant_ = nullptr;
  WriterIdentity identity_;
  std::shared_ptr<WriterSeq> seq_;
};

template <typename T>
std::size_t Writer<T>::matched() const {
  return detail::matched_readers(seq_->dds.load());
}

template <typename T>
bool Writer<T>::wait_acknowledged(std::chrono::milliseconds timeout) {
  return seq_ == nullptr || detail::wait_acknowledged(seq_->dds.load(), timeout);
}

}  // namespace devre
