#include "replay.h"

#include <algorithm>
#include <limits>

#include "devre/runtime/dds.h"
#include "devre/runtime/pattern.h"
#include "recorder/decoded.h"
#include "recorder/mcap.h"

namespace devre::recorder {

void mark_replayed(std::vector<std::uint8_t>& bytes, std::int64_t stamp_ns, std::int64_t origin_ns) {
  if (bytes.size() < kRawSourceOffset + 4 + 4 || bytes[0] != 0 || bytes[1] != 1) return;  // not a little-endian header
  auto put = [&](std::size_t at, std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) bytes[at + i] = static_cast<std::uint8_t>(v >> (8 * i));
  };
  put(4, static_cast<std::uint64_t>(stamp_ns), 8);
  put(kRawSourceOffset, static_cast<std::uint64_t>(common::SOURCE_REPLAY), 4);
  if (const std::size_t at = raw_origin_offset(bytes); at != 0) put(at, static_cast<std::uint64_t>(origin_ns), 8);
}

ReplayData ReplayData::load(const std::string& path, const ReplayOptions& options) {
  const Pattern include(options.topics.empty() ? ".*" : options.topics, "--topics");  // throws PatternError
  for (const auto& [from, to] : options.remap) {
    const TopicInfo* target = topics::find_named(to);
    if (target == nullptr) throw std::invalid_argument("--remap " + from + ":" + to + ": no topic " + to);
  }
  ReplayData data;
  data.path = path;
  std::map<std::uint16_t, const TopicInfo*> routes;
  std::map<std::uint16_t, std::string> channel_topic;
  bool first = true;
  std::uint64_t first_ns = 0;
  mcap::Decoders decoders(path);
  std::map<std::uint16_t, const introspect::Type*> reencode;  // channel -> this build's type
  mcap::Reader::Callbacks cb;
  cb.on_schema = [&](const mcap::Schema& schema) { decoders.schema(schema); };
  cb.on_channel = [&](const mcap::Channel& c) {
    decoders.channel(c);
    channel_topic[c.id] = c.topic;
    if (!include.matches(c.topic)) return;
    const auto remapped = options.remap.find(c.topic);
    const std::string name = remapped == options.remap.end() ? c.topic : remapped->second;
    const TopicInfo* info = topics::find_named(name);
    const TopicInfo* recorded = topics::find_named(c.topic);
    if (info == nullptr) {
      data.unknown_topics.insert(c.topic);
      return;
    }
    const std::string recorded_type = recorded != nullptr ? std::string(recorded->type_name) : c.metadata.count("dds_type") ? c.metadata.at("dds_type") : "";
    if (!recorded_type.empty() && recorded_type != info->type_name) {
      throw std::invalid_argument("--remap " + c.topic + ":" + name + ": " + c.topic + " carries " + recorded_type +
                                  ", " + name + " needs " + std::string(info->type_name));
    }
    routes[c.id] = info;
    // A schema that is not this build's IDL of the type: an older (or newer) contract.
    const introspect::Type* now = introspect::TypeLibrary::embedded().find(info->type_name);
    const mcap::Schema* schema = decoders.schema_of(c.id);
    if (now == nullptr || schema == nullptr) return;
    if (std::string(schema->data.begin(), schema->data.end()) == introspect::to_idl(*now)) return;
    // Only a schema that parses can convert; the samples of one that does not are played as they
    // are (what a reader of this build makes of them is its own check).
    try {
      decoders.type(c.id);
      reencode[c.id] = now;
    } catch (const std::exception&) {
    }
  };
  cb.on_message = [&](const mcap::Message& m) {
    if (first) {
      first_ns = m.log_time_ns;
      first = false;
    }
    const auto route = routes.find(m.channel_id);
    if (route == routes.end()) return;
    const std::uint64_t start = first_ns + static_cast<std::uint64_t>(std::max(0.0, options.start_s) * 1e9);
    if (m.log_time_ns < start) return;
    if (options.end_s >= 0 && m.log_time_ns > first_ns + static_cast<std::uint64_t>(options.end_s * 1e9)) return;
    ReplayMessage rm;
    rm.topic = route->second;
    rm.log_ns = m.log_time_ns;
    if (const auto again = reencode.find(m.channel_id); again != reencode.end()) {
      try {
        rm.bytes = introspect::encode(*again->second, decoders.decode(m));
        ++data.reencoded[std::string(rm.topic->name)];
      } catch (const std::exception&) {
        ++data.undecodable[std::string(rm.topic->name)];
        return;
      }
    } else {
      rm.bytes.assign(m.data, m.data + m.size);
    }
    rm.header.parse(rm.bytes);
    if (!options.source_ids.empty() && options.source_ids.count(rm.header.source_id()) == 0) return;
    ++data.per_topic[std::string(rm.topic->name)];
    data.messages.push_back(std::move(rm));
  };
  mcap::Reader::scan(path, cb);
  data.start_ns = first_ns + static_cast<std::uint64_t>(std::max(0.0, options.start_s) * 1e9);
  std::stable_sort(data.messages.begin(), data.messages.end(),
                   [](const ReplayMessage& a, const ReplayMessage& b) { return a.log_ns < b.log_ns; });
  data.end_ns = data.messages.empty() ? data.start_ns : data.messages.back().log_ns;
  return data;
}

Replayer::Replayer(Participant& bus, const ReplayData& data, bool tracked) : bus_(bus), data_(data) {
  route_.reserve(data.messages.size());
  for (const auto& m : data.messages) {
    const auto key = std::make_pair(std::string(m.topic->name), m.header.source_id());
    auto it = writers_.find(key);
    if (it == writers_.end()) {
      Out out;
      out.dds = bus.raw_writer(*m.topic);
      out.seq = bus.track_writer(*m.topic, m.header.source_id(), tracked, out.dds);
      it = writers_.emplace(key, std::move(out)).first;
    }
    route_.push_back(&it->second);
  }
}

void Replayer::start(std::int64_t t0_ns, double rate) {
  t0_ns_ = t0_ns;
  rate_ = rate > 0 ? rate : 1.0;
  next_ = 0;
}

std::int64_t Replayer::play_time(std::uint64_t t) const {
  const double rel = static_cast<double>(static_cast<std::int64_t>(t - data_.start_ns));
  return t0_ns_ + static_cast<std::int64_t>(rel / rate_);
}

std::int64_t Replayer::next_due_ns() const {
  if (done()) return std::numeric_limits<std::int64_t>::max();
  return play_time(data_.messages[next_].log_ns);
}

std::size_t Replayer::publish_due(std::int64_t now_ns) {
  std::size_t n = 0;
  while (!done() && play_time(data_.messages[next_].log_ns) <= now_ns) {
    const ReplayMessage& m = data_.messages[next_];
    Out& out = *route_[next_];
    RawSample raw;
    raw.bytes = m.bytes;
    // A stamp before the recording's start (a sample taken earlier than it was logged) keeps
    // its distance from the start.
    // The chain's origin moves with the stamp (0, not known, stays 0).
    const std::int64_t origin = m.header.origin_ns();
    mark_replayed(raw.bytes, play_time(static_cast<std::uint64_t>(m.header.stamp_ns())),
                  origin > 0 ? play_time(static_cast<std::uint64_t>(origin)) : 0);
    auto* dds = out.seq->dds.load(std::memory_order_acquire);
    if (dds->write(&raw)) {
      out.seq->seq.store(std::max(out.seq->seq.load(), m.header.seq()), std::memory_order_release);
      bus_.counters().samples_out.fetch_add(1, std::memory_order_relaxed);
      ++published_;
    }
    ++next_;
    ++n;
  }
  return n;
}

bool Replayer::wait_acknowledged(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  bool all = true;
  for (auto& [key, out] : writers_) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
    const auto ms = std::max<std::int64_t>(0, left.count());
    const eprosima::fastrtps::Duration_t d(static_cast<std::int32_t>(ms / 1000), static_cast<std::uint32_t>((ms % 1000) * 1'000'000));
    all = out.seq->dds.load()->wait_for_acknowledgments(d) == ReturnCode_t::RETCODE_OK && all;
  }
  return all;
}

std::size_t Replayer::min_matched() const {
  std::size_t least = std::numeric_limits<std::size_t>::max();
  for (const auto& [key, out] : writers_) {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    out.seq->dds.load()->get_publication_matched_status(status);
    least = std::min<std::size_t>(least, static_cast<std::size_t>(status.current_count));
  }
  return writers_.empty() ? 0 : least;
}

}  // namespace devre::recorder
