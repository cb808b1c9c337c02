#pragma once
// Replaying a recording: the recorded payloads published again on their topics with their
// original relative timing and each topic's QoS profile, every header marked SOURCE_REPLAY and
// its stamp moved onto the replay's clock. `devre replay` and the `replay` component (a device's
// `source: replay` in a scenario) are both this.
//
// A message logged at L plays at t0 + (L - start) / rate, with header.stamp_ns moved the same way
// (stamp -> t0 + (stamp - start) / rate), so a replayed sample is never ahead of the clock that
// plays it. One raw writer per (topic, header.source_id) keeps the recorded sequence numbers:
// in lockstep they are the writers' marks, so a reader sees a replayed sample at exactly the tick
// its original was seen.

#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "devre/runtime/bus.h"

namespace devre::recorder {

struct ReplayOptions {
  std::string topics = ".*";           // regular expression on the recorded topic name
  std::set<std::string> source_ids;    // only samples of these header.source_id (empty: all)
  std::map<std::string, std::string> remap;  // recorded topic -> topic to publish on (same type)
  double start_s = 0.0;                // from the recording's first message
  double end_s = -1.0;                 // < 0: to the end
};

struct ReplayMessage {
  const TopicInfo* topic;  // where it is published (after remap)
  std::uint64_t log_ns;
  std::vector<std::uint8_t> bytes;
  RawHeader header;
};

struct ReplayData {
  std::string path;
  std::uint64_t start_ns = 0;  // the recording's first message (+ start_s)
  std::uint64_t end_ns = 0;    // the last message kept
  std::vector<ReplayMessage> messages;  // by log time (file order among equals)
  std::map<std::string, std::uint64_t> per_topic;  // messages kept per topic (published name)
  std::set<std::string> unknown_topics;            // recorded topics not in the registry: skipped
  // Recorded with an older contract (the channel's schema is not this build's IDL of its type):
  // decoded with the file's own schema and encoded again with this build's, absent fields zero
  // (a recording from before header.origin_ns replays with origin 0, "not known"). Per topic.
  std::map<std::string, std::uint64_t> reencoded;
  std::map<std::string, std::uint64_t> undecodable;  // such samples that would not convert: skipped

  // Reads `path` (strictly: a damaged file is refused; `devre recover` it first). Throws
  // mcap::McapError for the file, std::invalid_argument for bad options.
  static ReplayData load(const std::string& path, const ReplayOptions& options);
  double duration_s() const { return messages.empty() ? 0.0 : static_cast<double>(end_ns - start_ns) * 1e-9; }
};

class Replayer {
 public:
  // Creates the writers. `tracked`: part of lockstep (marks), as in a scenario.
  Replayer(Participant& bus, const ReplayData& data, bool tracked);

  // Starts (or restarts, for --loop) playing at clock time `t0_ns` at `rate` times real time.
  void start(std::int64_t t0_ns, double rate);
  // Publishes every message due at `now_ns` (clock time); returns how many.
  std::size_t publish_due(std::int64_t now_ns);
  bool done() const { return next_ >= data_.messages.size(); }
  // Clock time at which the next message is due (INT64_MAX when done).
  std::int64_t next_due_ns() const;
  std::size_t published() const { return published_; }
  std::size_t position() const { return next_; }
  // Waits until every reliable reader has acknowledged what was published (or the timeout).
  bool wait_acknowledged(std::chrono::milliseconds timeout);
  // Matched readers of the writer with the fewest (for waiting on discovery).
  std::size_t min_matched() const;

 private:
  std::int64_t play_time(std::uint64_t t) const;
  struct Out {
    eprosima::fastdds::dds::DataWriter* dds = nullptr;
    std::shared_ptr<WriterSeq> seq;
  };
  Participant& bus_;
  const ReplayData& data_;
  std::map<std::pair<std::string, std::string>, Out> writers_;  // (topic, source_id)
  std::vector<Out*> route_;  // per message
  std::size_t next_ = 0;
  std::size_t published_ = 0;
  std::int64_t t0_ns_ = 0;
  double rate_ = 1.0;
};

// The default of what is never replayed: the clock, lockstep protocol and health of the recorded
// run (the run that plays has its own).
inline std::string default_replay_exclude() {
  return std::string(topics::kSimClock.info.name) + "|" + std::string(topics::kLockstep.info.name) + "|" +
         std::string(topics::kHealth.info.name);
}
// One expression for "matches `include` and not `exclude`" (exclude "" excludes nothing).
inline std::string replay_topics(const std::string& include, const std::string& exclude) {
  return "(?!(" + (exclude.empty() ? std::string("$^") : exclude) + ")$)(" + (include.empty() ? std::string(".*") : include) + ")";
}

// Publishes one sample as a replay: header.source = SOURCE_REPLAY, stamp moved to `stamp_ns`, and
// the chain's origin (header.origin_ns) to `origin_ns`.
void mark_replayed(std::vector<std::uint8_t>& bytes, std::int64_t stamp_ns, std::int64_t origin_ns);

}  // namespace devre::recorder
