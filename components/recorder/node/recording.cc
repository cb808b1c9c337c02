#include "recording.h"

#include <algorithm>

#include "devre/runtime/dds.h"
#include "devre/runtime/introspect.h"

namespace devre::recorder {

TopicChoice::TopicChoice(const std::string& include, const std::string& exclude)
    : include_(include.empty() ? ".*" : include, "--topics"), exclude_(exclude.empty() ? "$^" : exclude, "--exclude") {}

std::vector<const TopicInfo*> select_topics(const TopicChoice& choice, const std::vector<std::string>& vehicles) {
  std::vector<const TopicInfo*> chosen;
  for (const TopicInfo* t : topics::of_fleet(vehicles)) {
    if (choice(t->name)) chosen.push_back(t);
  }
  return chosen;
}

std::map<std::string, std::string> channel_metadata(const TopicInfo& topic, Participant& bus) {
  // The profile as written (a lockstep participant's endpoints are keep-all and reliable).
  using namespace eprosima::fastdds::dds;
  DataWriterQos qos;
  bus.publisher()->get_datawriter_qos_from_profile(std::string(topic.profile), qos);
  const bool reliable = qos.reliability().kind == RELIABLE_RELIABILITY_QOS;
  std::string durability = "volatile";
  if (qos.durability().kind == TRANSIENT_LOCAL_DURABILITY_QOS) durability = "transient_local";
  else if (qos.durability().kind != VOLATILE_DURABILITY_QOS) durability = "transient";
  const std::string history = qos.history().kind == KEEP_ALL_HISTORY_QOS
                                  ? "keep_all"
                                  : "keep_last " + std::to_string(qos.history().depth);
  return {
      {"dds_type", std::string(topic.type_name)},
      {"qos_profile", std::string(topic.profile)},
      {"qos", std::string(reliable ? "reliable" : "best_effort") + ", " + durability + ", " + history},
      {"summary", std::string(topic.summary)},
  };
}

Recording::Recording(Participant& bus, const std::vector<const TopicInfo*>& topics, Wakeup* wakeup) : bus_(bus) {
  for (const TopicInfo* t : topics) add(t, wakeup);
}

void Recording::add(const TopicInfo* t, Wakeup* wakeup) {
  for (const auto& tap : taps_) {
    if (tap.info->name == t->name) return;
  }
  // The topic's own profile: reliable topics are recorded reliably, best-effort ones match too.
  if (!bus_.typed(t->type_name)) {
    taps_.push_back(Tap{t, bus_.raw_reader(*t, kInboxSamples, wakeup), {}, -1});
  } else if (t->name == topics::kHealth.info.name) {
    taps_.push_back(Tap{t, {}, typed_as_raw(bus_, topics::kHealth), -1});
  } else if (t->name == topics::kRecorderCommand.info.name) {
    taps_.push_back(Tap{t, {}, typed_as_raw(bus_, topics::kRecorderCommand), -1});
  } else {
    throw BusError("the recorder cannot record " + std::string(t->name) + ": its participant already uses " +
                   std::string(t->type_name) + " typed");
  }
}

void Recording::add_foreign(const std::string& topic, const std::string& type_name, Wakeup* wakeup) {
  for (const auto& t : taps_) {
    if (t.info->name == topic) return;
  }
  Foreign& f = foreign_.emplace_back(Foreign{topic, type_name, {}});
  f.info = TopicInfo{f.name, f.type, qos::kSensor, "discovered on the bus; not in the DEVRE topic contract"};
  taps_.push_back(Tap{&f.info, bus_.raw_reader(f.info, kInboxSamples, wakeup, /*best_effort=*/true), {}, -1});
}

std::uint64_t Recording::inbox_overflow() const { return bus_.counters().inbox_overflow.load(); }

void Recording::open(const RecordOptions& options) {
  close();
  options_ = options;
  mcap::Writer::Options wo;
  wo.compression = options.compression;
  wo.chunk_bytes = options.chunk_bytes;
  wo.library = "devre recorder";
  writer_ = std::make_unique<mcap::Writer>(options.path, wo);
  path_ = options.path;
  schema_ids_.clear();
  for (auto& tap : taps_) tap.channel = -1;
  last_flush_ = std::chrono::steady_clock::now();
  last_flush_scenario_ns_ = bus_.clock().now_ns();
  last_log_ns_ = 0;
  messages_ = bytes_ = 0;
  per_topic_.clear();
}

std::uint16_t Recording::channel_of(Tap& tap) {
  if (tap.channel >= 0) return static_cast<std::uint16_t>(tap.channel);
  const std::string type_name(tap.info->type_name);
  auto it = schema_ids_.find(type_name);
  if (it == schema_ids_.end()) {
    const introspect::Type* type = introspect::TypeLibrary::embedded().find(type_name);
    std::uint16_t id = 0;  // a type outside the contract: no schema
    if (type != nullptr) {
      const std::string idl = introspect::to_idl(*type);
      id = writer_->add_schema(type_name, "omgidl", std::vector<std::uint8_t>(idl.begin(), idl.end()));
    }
    it = schema_ids_.emplace(type_name, id).first;
  }
  auto metadata = it->second != 0 ? channel_metadata(*tap.info, bus_)
                                  : std::map<std::string, std::string>{{"dds_type", type_name},
                                                                       {"summary", std::string(tap.info->summary)}};
  tap.channel = writer_->add_channel(it->second, std::string(tap.info->name), "cdr", metadata);
  return static_cast<std::uint16_t>(tap.channel);
}

void Recording::poll() {
  struct Item {
    std::uint64_t log_ns;
    std::size_t tap;
    RawSample sample;
  };
  std::vector<Item> items;
  const bool lockstep = bus_.clock().lockstep();
  const auto steady_now = std::chrono::steady_clock::now();
  const std::int64_t now_ns = bus_.clock().now_ns();
  for (std::size_t i = 0; i < taps_.size(); ++i) {
    auto taken = taps_[i].typed ? taps_[i].typed() : taps_[i].reader.take();
    for (auto& s : taken) {
      std::int64_t t = s.received_tick_ns >= 0 ? s.received_tick_ns : s.header().stamp_ns();
      if (!lockstep) {
        const auto age = std::chrono::duration_cast<std::chrono::nanoseconds>(steady_now - s.received).count();
        t = now_ns - std::max<std::int64_t>(0, age);
      }
      items.push_back(Item{static_cast<std::uint64_t>(std::max<std::int64_t>(0, t)), i, std::move(s)});
    }
  }
  if (writer_ == nullptr) {
    dropped_ += items.size();
    return;
  }
  // One order for the file: by log time, then topic (the registry's order), then arrival.
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) {
    return a.log_ns != b.log_ns ? a.log_ns < b.log_ns : a.tap < b.tap;
  });
  for (auto& item : items) {
    Tap& tap = taps_[item.tap];
    const std::uint64_t log_ns = std::max(item.log_ns, last_log_ns_);
    last_log_ns_ = log_ns;
    mcap::Message m;
    m.channel_id = channel_of(tap);
    m.sequence = static_cast<std::uint32_t>(item.sample.header().seq());
    m.log_time_ns = log_ns;
    m.publish_time_ns = lockstep || item.sample.source_timestamp_ns <= 0
                            ? static_cast<std::uint64_t>(std::max<std::int64_t>(0, item.sample.header().stamp_ns()))
                            : static_cast<std::uint64_t>(item.sample.source_timestamp_ns);
    m.data = item.sample.bytes.data();
    m.size = item.sample.bytes.size();
    writer_->write(m);
    ++messages_;
    bytes_ += m.size;
    ++per_topic_[std::string(tap.info->name)];
  }
  // In lockstep on the scenario clock: the wall clock would make a file's chunks, and so its
  // bytes, depend on how busy the machine was (two runs of one scenario must give one file).
  const auto now = std::chrono::steady_clock::now();
  const bool due = lockstep ? now_ns - last_flush_scenario_ns_ >= static_cast<std::int64_t>(options_.flush_s * 1e9)
                            : now - last_flush_ >= std::chrono::duration<double>(options_.flush_s);
  if (due) {
    writer_->flush();
    last_flush_ = now;
    last_flush_scenario_ns_ = now_ns;
  }
}

void Recording::close() {
  if (writer_ == nullptr) return;
  poll();
  writer_->close();
  writer_.reset();
}

}  // namespace devre::recorder
