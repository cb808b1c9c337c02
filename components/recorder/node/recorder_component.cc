#include "recorder_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include "devre/runtime/scenario.h"

namespace devre {

void RecorderComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"output", "topics", "exclude", "compression", "chunk_kb", "record", "rate_hz"});
  name_ = config.name;
  rate_hz_ = s.number_or("rate_hz", 10.0, Range::between(1.0, 1000.0));
  const std::string scenario = config.scenario != nullptr ? config.scenario->name() : "recording";
  options_.path = s.string_or("output", "out/" + scenario + "/" + config.name + ".mcap");
  options_.topics = s.string_or("topics", ".*");
  options_.exclude = s.string_or("exclude", "");
  options_.compression = *mcap::parse_compression(s.choice_or("compression", "zstd", {"zstd", "lz4", "none"}));
  options_.chunk_bytes = static_cast<std::size_t>(s.integer_or("chunk_kb", 1024, Range::between(1, 1 << 20))) << 10;
  record_at_start_ = s.boolean_or("record", true);
  try {
    // A fleet's: each vehicle's topics too.
    topics_ = recorder::select_topics(recorder::TopicChoice(options_.topics, options_.exclude),
                                      config.scenario != nullptr ? config.scenario->vehicle_names() : std::vector<std::string>{});
  } catch (const std::invalid_argument& e) {
    s.fail(s.has("exclude") && std::string(e.what()).rfind("--exclude", 0) == 0 ? "exclude" : "topics", e.what());
  }
  if (topics_.empty()) s.fail("topics", "matches no topic");
}

void RecorderComponent::activate(Context& ctx) {
  // Commands first: the recording then reads that topic typed too (one participant, one way).
  command_in_ = ctx.bus().reader(topics::kRecorderCommand, 16);
  recording_ = std::make_unique<recorder::Recording>(ctx.bus(), topics_, nullptr);
  started_once_ = false;
}

void RecorderComponent::start(Context& ctx, const std::string& path) {
  recorder::RecordOptions o = options_;
  if (!path.empty()) o.path = path;
  try {
    const auto dir = std::filesystem::path(o.path).parent_path();
    if (!dir.empty()) std::filesystem::create_directories(dir);
    recording_->open(o);
    spdlog::info("{}: recording {} topics to {}", name_, topics_.size(), o.path);
  } catch (const std::exception& e) {
    ctx.error(std::string("cannot record: ") + e.what());
  }
}

void RecorderComponent::stop(Context& ctx) {
  if (!recording_ || !recording_->is_open()) return;
  try {
    recording_->close();
    spdlog::info("{}: {} messages ({:.1f} MB) in {}", name_, recording_->messages(), recording_->bytes() / 1e6,
                 recording_->path());
  } catch (const std::exception& e) {
    ctx.error(std::string("closing the recording: ") + e.what());
  }
}

void RecorderComponent::step(Context& ctx) {
  if (!started_once_) {
    // In the first step, not in activate(): in lockstep that is the first tick.
    started_once_ = true;
    if (record_at_start_) start(ctx, "");
  }
  for (const auto& c : command_in_.take()) {
    if (!c.recorder().empty() && c.recorder() != name_) continue;
    if (c.header().stamp_ns() <= newest_command_ns_) continue;
    newest_command_ns_ = c.header().stamp_ns();
    if (c.record()) {
      stop(ctx);
      start(ctx, c.path());
    } else {
      stop(ctx);
    }
  }
  try {
    recording_->poll();
  } catch (const std::exception& e) {
    ctx.error(std::string("recording: ") + e.what());
  }
}

void RecorderComponent::deactivate(Context& ctx) { stop(ctx); }

void RecorderComponent::shutdown() {
  recording_.reset();
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::recorder() { return std::make_unique<RecorderComponent>(); }

}  // namespace devre
