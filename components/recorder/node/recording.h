#pragma once
// Recording DDS topics into MCAP: raw readers on the chosen topics (nothing is deserialised), one
// MCAP channel per topic with its type's IDL as an `omgidl` schema and `cdr` messages. The
// `recorder` component and `devre record` are both this.
//
//   log_time      real time: when the sample arrived, on the scenario clock (Unix ns)
//                 lockstep:  the tick at which it arrived (within one process, the tick it
//                            was written at), so that two runs of the same scenario give the
//                            same file and a replay plays each sample at the tick of its original
//   publish_time  real time: the writer's DDS source timestamp; lockstep: header.stamp_ns
//   sequence      the low 32 bits of header.seq
//
// Chunks are closed at least every `flush_s` of wall time (in lockstep: of scenario time, so
// that the chunks too are the same in every run), so a killed recorder loses at most that much.

#include <chrono>
#include <deque>
#include <functional>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "devre/runtime/bus.h"
#include "devre/runtime/pattern.h"
#include "recorder/mcap.h"

namespace devre::recorder {

struct RecordOptions {
  std::string path;
  std::string topics = ".*";  // regular expression (whole topic name)
  std::string exclude;        // regular expression; "" excludes nothing
  mcap::Compression compression = mcap::Compression::kZstd;
  std::size_t chunk_bytes = 1 << 20;
  double flush_s = 1.0;
};

// The topic names `include` matches (all when empty) and `exclude` does not (none when empty), as
// --topics and --exclude choose them. Throws PatternError naming the option of a bad expression.
class TopicChoice {
 public:
  TopicChoice(const std::string& include, const std::string& exclude);
  bool operator()(std::string_view name) const { return include_.matches(name) && !exclude_.matches(name); }

 private:
  Pattern include_, exclude_;
};

// The registry's topics that `choice` chooses, of every topic of a run with these vehicles
// (topics::of_fleet; none: the topics as declared).
std::vector<const TopicInfo*> select_topics(const TopicChoice& choice, const std::vector<std::string>& vehicles = {});

// The channel metadata the recorder writes for a topic: its QoS profile and what it means.
std::map<std::string, std::string> channel_metadata(const TopicInfo& topic, Participant& bus);

class Recording {
 public:
  // Samples each topic's reader holds between two polls (a 1 s chunk of the busiest topic many
  // times over); beyond it the oldest are dropped and counted (inbox_overflow).
  static constexpr std::size_t kInboxSamples = 100000;

  // Creates the readers at once (so that discovery runs while nothing is written yet).
  Recording(Participant& bus, const std::vector<const TopicInfo*>& topics, Wakeup* wakeup);

  // Opens (creates) the file. Throws mcap::McapError.
  void open(const RecordOptions& options);
  // Adds a topic of the contract that is not among the constructor's (a vehicle's, discovered by
  // `devre record` outside a scenario): recorded as those are. Ignored if it is already recorded.
  void add(const TopicInfo* topic, Wakeup* wakeup);
  // Adds a topic outside the contract that discovery found (`devre record`): read raw and best
  // effort (any writer matches), written without a schema (Foxglove lists it, cannot decode it).
  // Ignored if it is already recorded.
  void add_foreign(const std::string& topic, const std::string& type_name, Wakeup* wakeup);

  // Takes what the readers hold and writes it; flushes a chunk once per flush_s. Without an open
  // file, what arrives is dropped (and counted).
  void poll();
  // Writes everything still held, then the summary. Idempotent.
  void close();
  bool is_open() const { return writer_ != nullptr; }

  std::uint64_t messages() const { return messages_; }
  std::uint64_t bytes() const { return bytes_; }
  std::uint64_t dropped() const { return dropped_; }
  std::uint64_t inbox_overflow() const;
  const std::string& path() const { return path_; }
  // Messages written per topic.
  const std::map<std::string, std::uint64_t>& per_topic() const { return per_topic_; }

 private:
  struct Tap {
    const TopicInfo* info;
    Reader<RawSample> reader;
    // For a type this participant already uses typed (its own health, the recorder's
    // commands): a typed reader whose samples are serialized again.
    std::function<std::vector<RawSample>()> typed;
    int channel = -1;  // MCAP channel id once created
  };
  std::uint16_t channel_of(Tap& tap);

  Participant& bus_;
  std::vector<Tap> taps_;
  struct Foreign {
    std::string name, type;
    TopicInfo info;
  };
  std::deque<Foreign> foreign_;  // the TopicInfo of discovered topics points into these strings
  std::unique_ptr<mcap::Writer> writer_;
  std::map<std::string, std::uint16_t> schema_ids_;
  RecordOptions options_;
  std::string path_;
  std::chrono::steady_clock::time_point last_flush_{};
  std::int64_t last_flush_scenario_ns_ = 0;
  std::uint64_t last_log_ns_ = 0;
  std::uint64_t messages_ = 0, bytes_ = 0, dropped_ = 0;
  std::map<std::string, std::uint64_t> per_topic_;
};

}  // namespace devre::recorder
