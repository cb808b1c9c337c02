#include "replay_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include "recorder/mcap.h"

namespace devre {

void ReplayComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"file", "topics", "exclude", "remap", "start_s", "end_s", "rate_hz", "loop"});
  name_ = config.name;
  const bool device = config.role == Role::kSensor || config.role == Role::kActuator;
  rate_hz_ = s.number_or("rate_hz", 100.0, Range::between(1.0, 10000.0));
  loop_ = s.boolean_or("loop", false);
  recorder::ReplayOptions o;
  o.topics = recorder::replay_topics(s.string_or("topics", device ? "(sensors|actuators)/.*" : ".*"),
                                     s.string_or("exclude", recorder::default_replay_exclude()));
  if (auto remap = s.find("remap")) {
    for (const auto& [from, to] : remap->entries()) o.remap[from] = to.as_string();
  }
  o.start_s = s.number_or("start_s", 0.0, Range::at_least(0.0));
  o.end_s = s.number_or("end_s", -1.0, Range::at_least(-1.0));
  if (device) o.source_ids = {config.name};
  const std::string file = s.file_path("file").string();
  try {
    data_ = recorder::ReplayData::load(file, o);
  } catch (const mcap::McapError& e) {
    s.fail("file", e.what());
  } catch (const std::invalid_argument& e) {
    const std::string why = e.what();
    s.fail(why.rfind("--remap", 0) == 0 ? "remap" : "topics", why);
  }
  for (const auto& [topic, n] : data_.reencoded) {
    spdlog::info("{}: {}: {} samples recorded with an older contract, encoded again with this build's", config.name, topic, n);
  }
  for (const auto& [topic, n] : data_.undecodable) {
    spdlog::warn("{}: {}: {} samples of an older contract that do not convert: skipped", config.name, topic, n);
  }
  if (data_.messages.empty()) {
    s.fail("file", file + " holds no sample " + (device ? "of " + config.name + " " : std::string()) + "on topics matching '" +
                       o.topics + "'");
  }
}

void ReplayComponent::activate(Context& ctx) {
  replayer_ = std::make_unique<recorder::Replayer>(ctx.bus(), data_, /*tracked=*/true);
  started_ = false;
}

void ReplayComponent::step(Context& ctx) {
  const std::int64_t now = ctx.now_ns();
  if (!started_) {
    started_ = true;
    replayer_->start(now, 1.0);
    spdlog::info("{}: replaying {} samples ({:.1f} s) from {}", name_, data_.messages.size(), data_.duration_s(), data_.path);
  }
  replayer_->publish_due(now);
  if (replayer_->done() && loop_ && !ctx.lockstep()) {
    replayer_->start(now + static_cast<std::int64_t>(1e9 / rate_hz_), 1.0);
  }
}

void ReplayComponent::shutdown() { replayer_.reset(); }

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::replay() { return std::make_unique<ReplayComponent>(); }

}  // namespace devre
