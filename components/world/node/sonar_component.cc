#include "sonar_component.h"

#include "devre/builtin.h"

#include "devre/runtime/log.h"

#include <cmath>
#include <set>

#include "devre/runtime/scenario.h"
#include "devre/units.h"
#include "world/world_file.h"

namespace devre {
namespace {


// splitmix64: one independent seed per transducer from the instance's seed.
std::uint64_t mix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

struct NamedTransducer {
  std::string name;
  world::Transducer transducer;
};

std::vector<NamedTransducer> read_transducers(const ConfigNode& list) {
  if (!list.is_sequence()) list.fail("", "expected a list of transducers");
  std::vector<std::string> keys = world::Transducer::config_keys();
  keys.emplace_back("name");
  std::vector<NamedTransducer> out;
  std::set<std::string> names;
  for (const ConfigNode& item : list.items()) {
    if (!item.is_map()) item.fail("", "expected a map of transducer parameters (" + join(keys) + ")");
    item.allow_keys(keys);
    NamedTransducer t;
    t.name = item.string_or("name", "t" + std::to_string(out.size()));
    if (!names.insert(t.name).second) item.fail("name", "duplicate transducer name '" + t.name + "'");
    t.transducer = world::Transducer::from_config(item);
    out.push_back(std::move(t));
  }
  if (out.empty()) list.fail("", "needs at least one transducer");
  if (out.size() > 65535) list.fail("", "too many transducers (at most 65535)");
  return out;
}

sensors::RangeStatus to_idl(world::EchoStatus status) {
  switch (status) {
    case world::EchoStatus::kEcho:
      return sensors::RANGE_ECHO;
    case world::EchoStatus::kNoEcho:
      return sensors::RANGE_NO_ECHO;
    case world::EchoStatus::kBlanked:
      return sensors::RANGE_BLANKED;
  }
  return sensors::RANGE_NO_ECHO;
}

common::Vector3 to_idl(const Eigen::Vector3d& v) {
  common::Vector3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}

}  // namespace

void SonarComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "pose_from", "transducers", "cone", "noise", "driver"});
  if (config.scenario == nullptr) throw std::logic_error("sonar needs its scenario");
  const Scenario& scenario = *config.scenario;

  rate_hz_ = s.number_or("rate_hz", 10.0, {0.0, 200.0, true});
  const bool hybrid = scenario.mode() == "hybrid";
  pose_from_ =
      s.choice_or("pose_from", hybrid ? "navigation" : "truth", {"truth", "navigation"}) == "navigation"
          ? PoseFrom::kNavigation
          : PoseFrom::kTruth;

  // The transducers belong to the vehicle; the sensor section may replace the whole list.
  std::vector<NamedTransducer> transducers;
  if (s.has("transducers")) {
    transducers = read_transducers(s.child("transducers"));
  } else {
    std::optional<ConfigNode> vehicle_sonar;
    if (const auto& file = scenario.vehicle_of(config)) vehicle_sonar = file->find("sonar");
    if (!vehicle_sonar) {
      s.fail("transducers", "missing: give them here or as sonar.transducers in the vehicle file");
    }
    if (!vehicle_sonar->is_map()) vehicle_sonar->fail("", "expected a map with key 'transducers'");
    vehicle_sonar->allow_keys({"transducers"});
    transducers = read_transducers(vehicle_sonar->child("transducers"));
  }

  world::ConeSampling sampling;
  if (auto cone = s.find("cone")) {
    cone->allow_keys(world::ConeSampling::config_keys());
    sampling = world::ConeSampling::from_config(*cone);
  }
  noise_params_ = world::SonarNoiseParams{};
  if (auto noise = s.find("noise")) {
    noise->allow_keys(world::SonarNoiseParams::config_keys());
    noise_params_ = world::SonarNoiseParams::from_config(*noise);
  }

  check_driver(config);

  // Last, as it is the slow part: the world and its tracer (devre check validates the world too).
  const world::World w = world::load_world(scenario.require_world(config.name));
  tracer_ = std::make_shared<const world::GridTracer>(w.map);

  beams_.clear();
  names_.clear();
  for (const auto& t : transducers) {
    beams_.emplace_back(t.transducer, sampling);
    names_.push_back(t.name);
  }
  others_.configure(config);
  seed_ = scenario.seed_for(config.name);
  source_.emplace(config.name, config.source);
}

void SonarComponent::activate(Context& ctx) {
  noise_.clear();
  for (std::size_t i = 0; i < beams_.size(); ++i) noise_.emplace_back(noise_params_, mix64(seed_ + i));
  if (pose_from_ == PoseFrom::kTruth) {
    truth_in_ = ctx.bus().reader(topics::kSimState, 64);
  } else {
    nav_in_ = ctx.bus().reader(topics::kNavState, 64);
  }
  sources_ = ctx.bus().reader(topics::kSources, 16, &ctx.wakeup());
  others_.activate(ctx);
  out_ = ctx.bus().writer(topics::kSonar, WriterIdentity{common::SOURCE_VIRTUAL, ctx.name()});
  period_ns_ = s_to_ns(1.0 / rate_hz_);
  activated_ns_ = ctx.now_ns();
  next_publish_ns_ = activated_ns_;
  latest_.reset();
  stale_reported_ = false;
}

namespace {

// The terrain and the other vehicles' hulls, for one reading.
class WithHulls final : public world::RayTracer {
 public:
  WithHulls(const world::RayTracer& terrain, std::vector<std::pair<const dynamics::HullBox*, dynamics::Vector6d>> hulls)
      : terrain_(terrain), hulls_(std::move(hulls)) {}
  world::RayHit trace(const world::Ray& ray) const override { return nearer(ray, terrain_.trace(ray)); }
  void trace_batch(const world::Ray* rays, world::RayHit* hits, std::size_t count) const override {
    terrain_.trace_batch(rays, hits, count);  // the terrain's fast path, then the hulls
    for (std::size_t i = 0; i < count && !hulls_.empty(); ++i) hits[i] = nearer(rays[i], hits[i]);
  }

 private:
  world::RayHit nearer(const world::Ray& ray, world::RayHit hit) const {
    const Eigen::Vector3d o = ray.origin_E_m.cast<double>(), d = ray.direction_E.cast<double>();
    for (const auto& [hull, eta] : hulls_) {
      const auto t = hull->ray_entry(eta, o, d);
      if (t && *t <= static_cast<double>(ray.max_range_m) && *t < static_cast<double>(hit.distance_m)) {
        hit = {true, static_cast<float>(*t)};
      }
    }
    return hit;
  }

  const world::RayTracer& terrain_;
  std::vector<std::pair<const dynamics::HullBox*, dynamics::Vector6d>> hulls_;
};

}  // namespace

void SonarComponent::take_poses(Context& ctx) {
  others_.take();
  if (pose_from_ == PoseFrom::kTruth) {
    for (const auto& st : truth_in_.take()) {
      const auto& p = st.position_E_m();
      const auto& o = st.orientation();
      PoseSample ps;
      ps.pose.r_E_m = {p.x(), p.y(), p.z()};
      ps.pose.theta_rad = {o.roll_rad(), o.pitch_rad(), o.yaw_rad()};
      if (!ps.pose.r_E_m.allFinite() || !ps.pose.theta_rad.allFinite()) {
        ctx.reject(std::string(topics::kSimState.info.name), "position_E_m/orientation", "not finite");
        continue;
      }
      ps.stamp_ns = st.header().stamp_ns();
      latest_ = ps;
    }
  } else {
    for (const auto& n : nav_in_.take()) {
      PoseSample ps;
      ps.pose.r_E_m = {n.x_m(), n.y_m(), n.depth_m()};
      ps.pose.theta_rad = {0.0, 0.0, deg_to_rad(n.heading_deg())};
      if (!ps.pose.r_E_m.allFinite() || !ps.pose.theta_rad.allFinite()) {
        ctx.reject(std::string(topics::kNavState.info.name), "x_m/y_m/depth_m/heading_deg", "not finite");
        continue;
      }
      ps.stamp_ns = n.header().stamp_ns();
      latest_ = ps;
    }
  }
}

void SonarComponent::step(Context& ctx) {
  for (const auto& sel : sources_.take()) {
    if (source_->apply(sel)) spdlog::info("{}: source now {}", ctx.name(), to_string(source_->mode()));
  }
  take_poses(ctx);
  const std::int64_t now = ctx.now_ns();
  if (source_->mode() != SourceMode::kVirtual || now < next_publish_ns_) return;
  if (!latest_) {
    if (!stale_reported_ && now - activated_ns_ > 2'000'000'000) {
      const std::string topic(pose_from_ == PoseFrom::kTruth ? topics::kSimState.info.name
                                                             : topics::kNavState.info.name);
      const char* who = pose_from_ == PoseFrom::kTruth ? "the dynamics engine" : "navigation";
      ctx.health().set_fault(true, "no " + topic + " received: is " + who + " running?");
      stale_reported_ = true;
    }
    return;
  }
  if (stale_reported_) {
    ctx.health().set_fault(false);
    stale_reported_ = false;
  }
  publish(*latest_);
  next_publish_ns_ += period_ns_;
  if (next_publish_ns_ <= now) next_publish_ns_ = now + period_ns_;
}

void SonarComponent::publish(const PoseSample& ps) {
  const WithHulls world(*tracer_, others_.posed());
  for (std::size_t i = 0; i < beams_.size(); ++i) {
    const world::SonarBeam& beam = beams_[i];
    const world::Transducer& t = beam.transducer();
    const world::SonarReading r = beam.measure(world, ps.pose);
    sensors::SonarRange m;
    m.transducer(static_cast<std::uint16_t>(i));
    m.status(to_idl(r.status));
    m.range_m(r.status == world::EchoStatus::kEcho ? noise_[i].apply(r.range_m).range_m : 0.0);
    m.min_range_m(t.min_range_m);
    m.max_range_m(t.max_range_m);
    m.aperture_deg(t.aperture_deg);
    m.mount_G_m(to_idl(t.mount_G_m));
    m.axis_G(to_idl(t.axis_G.normalized()));
    out_.write_stamped(m, ps.stamp_ns);
  }
}

void SonarComponent::shutdown() {
  std::uint64_t readings = 0, glitches = 0;
  for (const auto& n : noise_) {
    readings += n.readings();
    glitches += n.glitches();
  }
  if (glitches > 0) spdlog::info("sonar: {} echoes, {} with a multipath glitch", readings, glitches);
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::sonar() { return std::make_unique<SonarComponent>(); }

}  // namespace devre
