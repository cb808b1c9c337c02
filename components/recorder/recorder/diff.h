#pragma once
// Two recordings compared sample by sample, topic by topic (devre diff). No DDS.
//
// Each file's messages are decoded with its own schemas (decoded.h) and flattened into field
// paths; times (log times, header stamps and origins) are taken from each file's first message, so
// two runs started at different wall times compare. The samples of a topic are sorted by (time,
// source_id) and paired in order; a pair differs where a numeric field differs by more than
// `tolerance` (header.stamp_ns and origin_ns by more than the time tolerance), another field is unequal, or a
// field is missing on one side.

#include <cstddef>
#include <set>
#include <string>
#include <vector>

namespace devre::mcap {

struct DiffOptions {
  std::string topics = ".*";       // regular expression (ECMAScript) of the topics compared
  double tolerance = 1e-9;         // numeric fields
  double time_tolerance_s = 0.0;   // log times and header stamps [s]
  std::set<std::string> ignore;    // field paths not compared
  bool compare_source = false;     // header.source is ignored unless set
  std::size_t max_lines = 5;       // differing pairs described per topic
};

struct TopicDiff {
  std::string topic;
  std::size_t count_a = 0, count_b = 0;  // messages in each file
  std::size_t paired = 0;                // min(count_a, count_b)
  std::size_t differing = 0;             // pairs that differ
  std::string max_field;                 // the numeric field with the largest difference
  double max_abs = 0.0;
  std::vector<std::string> lines;        // the first max_lines differing pairs, described
  bool same() const { return differing == 0 && count_a == count_b; }
};

struct DiffResult {
  std::vector<TopicDiff> topics;  // every topic in either file, by name
  std::size_t differing_topics() const;
};

// Throws PatternError for a bad `topics` expression and std::runtime_error (one line, naming
// the file) for a file that cannot be read or decoded.
DiffResult diff_recordings(const std::string& a, const std::string& b, const DiffOptions& options);

}  // namespace devre::mcap
