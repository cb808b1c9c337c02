#include "state_sensor_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include "devre/runtime/scenario.h"
#include "dynamics/vehicle_params.h"
#include "devre/runtime/fault_list.h"
#include "sensors/table1.h"

namespace devre {
namespace {

struct Defaults {
  const char* unit;       // suffix of the error keys
  double mean, sigma;     // Table 1
  double rate_hz;
};

// Table 1 of the paper. Compass 2 has its own line; any other compass gets compass 1's.
Defaults defaults_for(StateSensorComponent::Kind kind, const std::string& name) {
  using K = StateSensorComponent::Kind;
  switch (kind) {
    case K::kCompass: {
      const auto e = name == "compass2" ? table1::kCompass2 : table1::kCompass1;
      return {"deg", e.mean, e.sigma, 10.0};
    }
    case K::kSpeed: return {"mps", table1::kSpeedometer.mean, table1::kSpeedometer.sigma, 10.0};
    case K::kDepth: return {"m", table1::kDepthSensor.mean, table1::kDepthSensor.sigma, 10.0};
    case K::kBottle: return {"bar", table1::kPressureSensor.mean, table1::kPressureSensor.sigma, 1.0};
    case K::kLeak: return {"", 0.0, 0.0, 1.0};  // a switch: no error model
  }
  return {"", 0, 0, 1};
}

}  // namespace

namespace {

hardware::DeviceKind device_kind(StateSensorComponent::Kind kind) {
  using K = StateSensorComponent::Kind;
  switch (kind) {
    case K::kCompass: return hardware::DeviceKind::kCompass;
    case K::kSpeed: return hardware::DeviceKind::kSpeed;
    case K::kDepth: return hardware::DeviceKind::kDepth;
    case K::kBottle: return hardware::DeviceKind::kBottle;
    case K::kLeak: return hardware::DeviceKind::kLeak;
  }
  return hardware::DeviceKind::kCompass;
}

}  // namespace

void StateSensorComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  name_ = config.name;
  const Defaults d = defaults_for(kind_, config.name);
  const std::string mean_key = std::string("error_mean_") + d.unit;
  const std::string sigma_key = std::string("error_sigma_") + d.unit;
  std::vector<std::string> keys{"rate_hz", "driver"};
  if (kind_ != Kind::kLeak) keys.insert(keys.end(), {mean_key, sigma_key});
  if (kind_ == Kind::kSpeed) keys.push_back("dead_zone_mps");
  if (kind_ == Kind::kDepth || kind_ == Kind::kBottle) {
    keys.insert(keys.end(), {"atmospheric_pressure_bar", "water_density_kgm3", "gravity_mps2"});
  }
  if (kind_ == Kind::kBottle) keys.insert(keys.end(), {"hull_volume_m3", "bottle_volume_m3", "initial_pressure_bar"});
  s.allow_keys(keys);

  rate_hz_ = s.number_or("rate_hz", d.rate_hz, {0.0, 1000.0, true});
  error_mean_ = kind_ == Kind::kLeak ? 0.0 : s.number_or(mean_key, d.mean);
  error_sigma_ = kind_ == Kind::kLeak ? 0.0 : s.number_or(sigma_key, d.sigma, Range::at_least(0.0));
  dead_zone_mps_ = s.number_or("dead_zone_mps", 0.05, Range::at_least(0.0));
  // The vehicle file, parsed by its one parser (dynamics/vehicle_params.h): the water and the air
  // system, which the sensor's own section may override.
  std::optional<dynamics::VehicleParams> vehicle;
  if (config.scenario != nullptr && config.scenario->vehicle_of(config)) vehicle = dynamics::load_vehicle(*config.scenario->vehicle_of(config));
  const sensors_core::Hydrostatics water = sensors_core::hydrostatics_of(vehicle);
  hydro_.atmospheric_pressure_bar =
      s.number_or("atmospheric_pressure_bar", water.atmospheric_pressure_bar, {0.0, 10.0, true});
  hydro_.water_density_kgm3 = s.number_or("water_density_kgm3", water.water_density_kgm3, Range::between(900.0, 1100.0));
  hydro_.gravity_mps2 = s.number_or("gravity_mps2", water.gravity_mps2, Range::between(9.7, 9.9));
  if (kind_ == Kind::kBottle) {
    auto value = [&](const char* key, const std::optional<double>& from_vehicle, const char* vehicle_key) {
      if (s.has(key)) return s.number(key, Range::positive());
      if (from_vehicle) return *from_vehicle;
      s.fail(key, std::string("missing: give it here or as ") + vehicle_key + " in the vehicle file");
    };
    hull_volume_m3_ = value("hull_volume_m3", vehicle ? vehicle->hull_volume_m3 : std::nullopt, "hull.volume_m3");
    bottle_volume_m3_ = value("bottle_volume_m3", vehicle ? vehicle->bottle_volume_m3 : std::nullopt, "bottle.volume_m3");
    initial_bottle_bar_ = value("initial_pressure_bar", vehicle ? vehicle->bottle_initial_pressure_bar : std::nullopt,
                                "bottle.initial_pressure_bar");
  }
  driver_config_ = driver_section(config, device_kind(kind_));
  seed_ = config.scenario != nullptr ? config.scenario->seed_for(config.name) : 1;
  fault_class_ = faults::device_of_kind(config.kind);
  faults_ = faults::ReadingFaults(
      config.scenario != nullptr ? faults::scenario_faults_of(*config.scenario, config.name) : std::vector<faults::Fault>{},
      config.scenario != nullptr ? config.scenario->seed_for(config.name + "/faults") : 1);
  faults_stamp_ns_ = std::numeric_limits<std::int64_t>::min();
  source_.emplace(config.name, config.source);
}

void StateSensorComponent::activate(Context& ctx) {
  error_.emplace(error_mean_, error_sigma_, seed_);
  if (kind_ == Kind::kBottle) bottle_.emplace(hull_volume_m3_, bottle_volume_m3_, initial_bottle_bar_);
  state_ = ctx.bus().reader(topics::kSimState, 512);
  sources_ = ctx.bus().reader(topics::kSources, 16, &ctx.wakeup());
  faults_in_ = ctx.bus().reader(topics::kFaults, 16, &ctx.wakeup());
  virtual_out_.open(ctx, kind_, common::SOURCE_VIRTUAL);
  if (driver_config_ && !ctx.lockstep()) {
    real_out_.open(ctx, kind_, common::SOURCE_REAL);  // the physical sensor: the same topic, marked real
    driver_ = std::make_unique<SensorDriver>(ctx.name(), device_kind(kind_), *driver_config_, rate_hz_, ctx.clock(),
                                             ctx.wakeup());
  }
  if (source_->mode() == SourceMode::kReal) {
    require_real_time(ctx, ctx.name() + " (source real)");
    driver_->ensure_started();
  }
  faults_.replace(faults::on_clock(faults_.faults(), ctx.clock().epoch_ns()));  // onto the stamps
  period_ns_ = s_to_ns(1.0 / rate_hz_);
  activated_ns_ = ctx.now_ns();
  next_publish_ns_ = activated_ns_;
}

void StateSensorComponent::follow_sources(Context& ctx) {
  for (const auto& sel : sources_.take()) {
    const SourceMode before = source_->mode();
    if (!source_->apply(sel)) continue;
    if (source_->mode() == SourceMode::kReal && !driver_) {
      const std::string why = ctx.lockstep() ? "real hardware does not run in lockstep"
                                             : "no driver: the scenario gives this sensor no driver: section";
      ctx.reject(std::string(topics::kSources.info.name), "entries." + ctx.name(), "real refused: " + why);
      source_->revert(before);
      continue;
    }
    spdlog::info("{}: source now {}", ctx.name(), to_string(source_->mode()));
    awaiting_real_ = source_->mode() == SourceMode::kReal && before == SourceMode::kVirtual;
    if (source_->mode() == SourceMode::kReal) driver_->ensure_started();
  }
}

void StateSensorComponent::follow_faults(Context& ctx) {
  if (faults::follow(ctx, faults_in_, faults_stamp_ns_, fault_class_, 0, faults_)) {
    fault_in_force_ = nullptr;  // the log says again which one is in force
  }
}

void StateSensorComponent::emit(Context& ctx, Output& out, double value, std::int64_t stamp_ns) {
  if (faults_.empty()) {
    out.write(value, stamp_ns);
    return;
  }
  // The fault layer: between the reading, whatever its source, and the topic.
  fault_out_.clear();
  faults_.apply(value, stamp_ns, ctx.now_ns(), fault_out_);
  for (const auto& o : fault_out_) out.write(o.value, o.stamp_ns);
  const faults::Fault* f = faults_.active(stamp_ns);
  if (f != fault_in_force_) {
    const std::int64_t epoch = ctx.clock().epoch_ns();
    if (f != nullptr) spdlog::warn("{}: fault {} from {:.3f} s", ctx.name(), faults::to_string(f->kind), ns_to_s(f->start_ns - epoch));
    else spdlog::info("{}: fault {} cleared at {:.3f} s", ctx.name(), faults::to_string(fault_in_force_->kind), ns_to_s(stamp_ns - epoch));
    fault_in_force_ = f;
  }
}

void StateSensorComponent::publish_real(Context& ctx) {
  if (!driver_) return;
  const bool real = source_->mode() == SourceMode::kReal;
  for (const auto& m : driver_->take()) {
    if (!real) continue;  // the device goes on talking; only the source in force is published
    // Bridging a swap to real, the virtual twin may already have covered the instant of a device
    // sample that arrived just before it went out: that sample goes nowhere (counted), so that
    // the device's samples stay in time order on its topic.
    if (m.stamp_ns <= last_virtual_ns_) {
      ++out_of_order_;
      continue;
    }
    last_real_ns_ = m.stamp_ns;
    emit(ctx, real_out_, m.value, m.stamp_ns);
    awaiting_real_ = false;
    if (stale_reported_) {  // the virtual twin's complaint (no sim/state) is no longer the point
      ctx.health().set_fault(false);
      stale_reported_ = false;
    }
  }
  if (driver_->started()) driver_->report(ctx, real);
}

void StateSensorComponent::step(Context& ctx) {
  follow_sources(ctx);
  follow_faults(ctx);
  publish_real(ctx);
  const auto states = state_.take();
  for (const auto& st : states) {
    const auto& p = st.position_E_m();
    const auto& o = st.orientation();
    if (!std::isfinite(p.z()) || !std::isfinite(o.yaw_rad()) || !std::isfinite(st.linear_velocity_G_mps().x())) {
      ctx.reject(std::string(topics::kSimState.info.name), "position_E_m/orientation/velocity", "not finite");
      continue;
    }
    // The bottle integrates every pressure rise, so it sees every state, not only published ones.
    if (bottle_) bottle_->update(sensors_core::pressure_bar(hydro_, p.z()));
  }
  const std::int64_t now = ctx.now_ns();
  // Make before break: after a switch to real the virtual twin goes on until the device's first
  // sample, so that the swap leaves no gap longer than one period.
  const bool bridging = source_->mode() == SourceMode::kReal && awaiting_real_;
  if ((source_->mode() != SourceMode::kVirtual && !bridging) || now < next_publish_ns_) return;
  const auto& latest = state_.latest();
  if (!latest) {
    if (!stale_reported_ && now - activated_ns_ > 2'000'000'000) {
      ctx.health().set_fault(true, "no sim/state received: is the dynamics engine running?");
      stale_reported_ = true;
    }
    return;
  }
  if (stale_reported_) {
    ctx.health().set_fault(false);
    stale_reported_ = false;
  }
  publish(ctx, *latest);
  next_publish_ns_ += period_ns_;
  if (next_publish_ns_ <= now) next_publish_ns_ = now + period_ns_;
}

void StateSensorComponent::publish(Context& ctx, const sim::State& st) {
  (void)ctx;
  std::int64_t stamp = st.header().stamp_ns();  // measured at the simulated instant
  double value = 0.0;
  switch (kind_) {
    case Kind::kCompass:
      value = sensors_core::compass_heading_deg(st.orientation().yaw_rad(), error_->sample());
      break;
    case Kind::kSpeed: {
      const auto& o = st.orientation();
      const auto& c = st.water_current_E_mps();
      const double rel = sensors_core::relative_surge_mps(
          {st.linear_velocity_G_mps().x(), o.roll_rad(), o.pitch_rad(), o.yaw_rad(), c.x(), c.y(), c.z()});
      const double err = error_->sample();  // drawn always, so the stream does not depend on speed
      value = sensors_core::water_speed_reading_mps(rel, dead_zone_mps_, err);
      break;
    }
    case Kind::kDepth: value = sensors_core::pressure_bar(hydro_, st.position_E_m().z() + error_->sample()); break;
    case Kind::kBottle: value = bottle_->bottle_bar() + error_->sample(); break;
    case Kind::kLeak: value = 0.0; break;  // the simulated hull is dry
  }
  // At a swap to virtual the simulated instant may lag the device's last arrival stamp (by up to a
  // dynamics period): the first virtual samples are stamped just after it, keeping time order
  // without a gap.
  if (stamp <= last_real_ns_) {
    stamp = last_real_ns_ + 1;
    ++out_of_order_;
  }
  last_virtual_ns_ = stamp;
  emit(ctx, virtual_out_, value, stamp);
}

void StateSensorComponent::Output::open(Context& ctx, Kind kind, common::Source source) {
  kind_ = kind;
  const WriterIdentity id{source, ctx.name()};
  switch (kind) {
    case Kind::kCompass: compass_ = ctx.bus().writer(topics::kCompass, id); break;
    case Kind::kSpeed: speed_ = ctx.bus().writer(topics::kWaterSpeed, id); break;
    case Kind::kDepth: depth_ = ctx.bus().writer(topics::kDepthPressure, id); break;
    case Kind::kBottle: bottle_ = ctx.bus().writer(topics::kBottlePressure, id); break;
    case Kind::kLeak: leak_ = ctx.bus().writer(topics::kLeak, id); break;
  }
}

namespace {

// One reading as its kind's message, stamped with the instant it was measured at.
template <typename T, typename Set>
void write_reading(Writer<T>& writer, std::int64_t stamp_ns, Set&& set) {
  T m;
  set(m);
  writer.write_stamped(m, stamp_ns);
}

}  // namespace

void StateSensorComponent::Output::write(double value, std::int64_t stamp_ns) {
  switch (kind_) {
    case Kind::kCompass: write_reading(compass_, stamp_ns, [&](sensors::Heading& m) { m.heading_deg(value); }); break;
    case Kind::kSpeed: write_reading(speed_, stamp_ns, [&](sensors::WaterSpeed& m) { m.speed_mps(value); }); break;
    case Kind::kDepth: write_reading(depth_, stamp_ns, [&](sensors::Pressure& m) { m.pressure_bar(value); }); break;
    case Kind::kBottle:
      write_reading(bottle_, stamp_ns, [&](sensors::BottlePressure& m) { m.pressure_bar(value); });
      break;
    case Kind::kLeak: write_reading(leak_, stamp_ns, [&](sensors::Leak& m) { m.water(value >= 0.5); }); break;
  }
}

void StateSensorComponent::shutdown() {
  if (out_of_order_ > 0) {
    spdlog::info("{}: {} samples dropped or restamped at a swap to keep the twins' stamps in order", name_,
                 out_of_order_);
  }
  if (driver_) driver_->stop();
  driver_.reset();
}

// The kinds' factories (devre/builtin.h).
std::unique_ptr<Component> builtin::compass() { return std::make_unique<StateSensorComponent>(StateSensorComponent::Kind::kCompass); }
std::unique_ptr<Component> builtin::speed() { return std::make_unique<StateSensorComponent>(StateSensorComponent::Kind::kSpeed); }
std::unique_ptr<Component> builtin::depth() { return std::make_unique<StateSensorComponent>(StateSensorComponent::Kind::kDepth); }
std::unique_ptr<Component> builtin::bottle() { return std::make_unique<StateSensorComponent>(StateSensorComponent::Kind::kBottle); }
std::unique_ptr<Component> builtin::leak() { return std::make_unique<StateSensorComponent>(StateSensorComponent::Kind::kLeak); }

}  // namespace devre
