#pragma once
// A recording's messages decoded with the schemas stored in the file itself (its own IDL, parsed by
// the introspection), not with this build's IDL: a recording stays readable when the contract
// moves on. No DDS. Used by devre info, export, plot and diff, and by diff_recordings (diff.h).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "devre/runtime/introspect.h"
#include "recorder/mcap.h"

namespace devre::mcap {

// The schemas and channels of a file, with a decoder per channel.
class Decoders {
 public:
  explicit Decoders(std::string path) : path_(std::move(path)) {}
  void schema(const Schema& s) { schemas_[s.id] = s; }
  void channel(const Channel& c) { channels_[c.id] = c; }
  const Channel& channel_of(std::uint16_t id) const { return channels_.at(id); }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  // The file's first message (any topic) starts the time axis of every command.
  void see(const Message& m) {
    if (!have_first_) first_ns_ = m.log_time_ns;
    have_first_ = true;
  }
  std::uint64_t first_ns() const { return first_ns_; }
  double seconds_since_first(std::uint64_t t_ns) const { return static_cast<double>(t_ns - first_ns_) * 1e-9; }
  // The channel's schema, nullptr for none.
  const Schema* schema_of(std::uint16_t channel) const {
    auto it = schemas_.find(channels_.at(channel).schema_id);
    return it == schemas_.end() ? nullptr : &it->second;
  }
  std::string schema_name(std::uint16_t channel) const {
    const Schema* s = schema_of(channel);
    return s == nullptr ? "" : s->name;
  }
  // The channel's type, parsed from its schema on first use. Throws std::runtime_error (one line).
  const introspect::Type& type(std::uint16_t channel);
  // A message decoded against its channel's type. Throws std::runtime_error (one line).
  nlohmann::ordered_json decode(const Message& m);

 private:
  std::string path_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::map<std::uint16_t, std::unique_ptr<introspect::TypeLibrary>> libraries_;
  std::map<std::uint16_t, const introspect::Type*> types_;
  std::uint64_t first_ns_ = 0;
  bool have_first_ = false;
};

// Reader callbacks that feed `d` the file's schemas and channels and hand every message to
// on_message after `d` has seen it.
Reader::Callbacks callbacks(Decoders& d, std::function<void(const Message&)> on_message);

// Flattens a decoded sample into dotted paths: header.stamp_ns, position_m.x, rpm[0].
void flatten(const nlohmann::ordered_json& v, const std::string& prefix,
             std::vector<std::pair<std::string, nlohmann::ordered_json>>& out);

}  // namespace devre::mcap
