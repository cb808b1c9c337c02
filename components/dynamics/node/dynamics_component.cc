#include "dynamics_component.h"

#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include <algorithm>

#include <cmath>

#include "devre/runtime/scenario.h"
#include "devre/units.h"
#include "world/world_file.h"

namespace devre {

void DynamicsComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys(
      {"publish_rate_hz", "command_timeout_s", "initial_position_m", "initial_orientation_deg", "disturbance"});
  terrain_.reset();
  if (config.scenario != nullptr && config.scenario->world()) {
    terrain_ = std::make_shared<world::HeightMap>(world::load_world(*config.scenario->world()).map);
  }
  if (config.scenario == nullptr) throw std::logic_error("dynamics needs its scenario");
  params_ = dynamics::load_vehicle(config.scenario->require_vehicle(config));
  publish_rate_hz_ = s.number_or("publish_rate_hz", 50.0, {0.0, 1.0 / params_->dt_s, true});
  command_timeout_ns_ = s_to_ns(s.number_or("command_timeout_s", 0.5, Range::positive()));
  if (s.has("initial_position_m")) {
    const auto p = s.numbers("initial_position_m", 3);
    eta0_.head<3>() << p[0], p[1], p[2];
  }
  if (s.has("initial_orientation_deg")) {
    const auto o = s.numbers("initial_orientation_deg", 3, Range::between(-180, 360));
    if (std::abs(o[1]) >= 89.0) s.child("initial_orientation_deg").fail("", "pitch must be within (-89, 89) deg");
    eta0_.tail<3>() << deg_to_rad(o[0]), deg_to_rad(o[1]), deg_to_rad(o[2]);
  }
  // A fleet's vehicle starts at its `start:` unless this section says otherwise; the others'
  // hulls are in its world.
  if (const VehicleSpec* v = config.scenario->spec_of(config)) {
    if (v->start_position_m && !s.has("initial_position_m")) {
      eta0_.head<3>() << (*v->start_position_m)[0], (*v->start_position_m)[1], (*v->start_position_m)[2];
    }
    if (v->start_heading_deg && !s.has("initial_orientation_deg")) eta0_(5) = deg_to_rad(*v->start_heading_deg);
  }
  others_.configure(config);
  disturbance_params_.reset();
  if (const auto d = s.find("disturbance")) {
    d->allow_keys({"force_sd_n", "moment_sd_nm", "time_constant_s"});
    dynamics::DisturbanceParams p;
    if (d->has("force_sd_n")) {
      const auto f = d->numbers("force_sd_n", 3, Range::between(0.0, 1000.0));
      p.sigma.head<3>() << f[0], f[1], f[2];
    }
    if (d->has("moment_sd_nm")) {
      const auto m = d->numbers("moment_sd_nm", 3, Range::between(0.0, 1000.0));
      p.sigma.tail<3>() << m[0], m[1], m[2];
    }
    p.time_constant_s = d->number_or("time_constant_s", p.time_constant_s, {0.0, 3600.0, true});
    if (p.any()) disturbance_params_ = p;
  }
  seed_ = config.scenario->seed_for(config.name);
  model_.emplace(*params_);  // validates once more; load_vehicle has named any bad key
  actuators_.clear();
  for (const auto& i : config.scenario->instances()) {
    if (i.role == Role::kActuator && i.vehicle == config.vehicle) actuators_.emplace_back(i.name, i.source);
  }
}

bool DynamicsComponent::simulating(Context& ctx) {
  for (const auto& sel : sources_in_.take()) {
    for (auto& a : actuators_) a.apply(sel);
  }
  const bool sim = actuators_.empty() || std::any_of(actuators_.begin(), actuators_.end(), [](const SourceFollower& a) {
                     return a.mode() == SourceMode::kVirtual;
                   });
  if (sim == idle_) {
    if (sim) spdlog::info("{}: a virtual actuator drives the vehicle: simulating", ctx.name());
    else spdlog::info("{}: every actuator is real: the simulated vehicle idles (no sim/state)", ctx.name());
    idle_ = !sim;
  }
  return sim;
}

void DynamicsComponent::activate(Context& ctx) {
  state_ = model_->make_state(eta0_);
  disturbance_.reset();
  if (disturbance_params_) disturbance_.emplace(*disturbance_params_, seed_);
  thrusters_in_ = ctx.bus().reader(topics::kSimThrusters, 64);
  state_out_ = ctx.bus().writer(topics::kSimState, ctx.identity());
  if (!ctx.lockstep()) clock_out_ = ctx.bus().writer(topics::kSimClock, ctx.identity());
  contact_out_ = ctx.bus().writer(topics::kSimContact, ctx.identity());
  sources_in_ = ctx.bus().reader(topics::kSources, 16, &ctx.wakeup());
  idle_ = false;
  hull_.emplace(params_->dimensions_m);
  others_.activate(ctx);
  in_contact_ = false;
  contacts_ = 0;
  dt_ns_ = s_to_ns(params_->dt_s);
  start_ns_ = ctx.now_ns();
  sim_ns_ = 0;
  skipped_ns_ = 0;
  diverged_ = false;
  // The first state goes out at the first step (t = 0 in lockstep): nothing is written before
  // every reader has matched.
}

void DynamicsComponent::step(Context& ctx) {
  const std::int64_t now = ctx.now_ns();
  const std::string topic(topics::kSimThrusters.info.name);
  for (const auto& t : thrusters_in_.take()) {
    if (static_cast<int>(t.omega_radps().size()) != model_->thruster_count()) {
      ctx.reject(topic, "omega_radps", "has " + std::to_string(t.omega_radps().size()) + " entries, the vehicle has " +
                                           std::to_string(model_->thruster_count()) + " thrusters");
      continue;
    }
    dynamics::ThrusterVector cmd = dynamics::ThrusterVector::Zero();
    for (std::size_t i = 0; i < t.omega_radps().size(); ++i) cmd(static_cast<Eigen::Index>(i)) = t.omega_radps()[i];
    if (!model_->valid_command(cmd)) {
      ctx.reject(topic, "omega_radps", "not finite");  // never integrated
      continue;
    }
    command_ = cmd;
    command_seen_ns_ = now;
  }
  const bool stale = now - command_seen_ns_ > command_timeout_ns_;
  if (stale != command_stale_) {
    if (stale) spdlog::info("{}: no fresh {}: propellers held at zero", ctx.name(), topic);
    command_stale_ = stale;
  }
  const dynamics::ThrusterVector cmd = stale ? dynamics::ThrusterVector::Zero() : command_;
  others_.take();

  if (diverged_) return;  // FAULT for good: no more states

  const std::int64_t target_ns = now - start_ns_;
  if (!simulating(ctx)) {
    // The vehicle is real: time goes on, the simulated one stays where it is.
    if (target_ns > sim_ns_) sim_ns_ += (target_ns - sim_ns_) / dt_ns_ * dt_ns_;
    publish_clock(ctx, start_ns_ + sim_ns_);
    return;
  }
  // Integrate up to the scenario clock's now.
  std::int64_t todo = target_ns > sim_ns_ ? (target_ns - sim_ns_) / dt_ns_ : 0;
  const std::int64_t max_steps = static_cast<std::int64_t>(kMaxCatchUpS / params_->dt_s);
  if (!ctx.lockstep() && todo > max_steps) {
    // Fallen behind the wall clock: integrate the newest max_steps and skip the rest.
    const std::int64_t skip = (todo - max_steps) * dt_ns_;
    sim_ns_ += skip;
    skipped_ns_ += skip;
    ctx.health().add_skipped_ns(skip);
    todo = max_steps;
  }
  for (std::int64_t k = 0; k < todo; ++k) {
    const dynamics::Vector6d before = state_.eta;
    const auto status = disturbance_ ? model_->step(state_, cmd, params_->dt_s, disturbance_->advance(params_->dt_s))
                                     : model_->step(state_, cmd, params_->dt_s);
    if (status != dynamics::StepStatus::kOk) {
      diverged_ = true;
      const std::string why = "the model diverged at t = " + std::to_string(ns_to_s(sim_ns_)) + " s (step " +
                              std::to_string(state_.step) + "): " + dynamics::to_string(status) +
                              "; no more sim/state until restarted";
      ctx.error(why);
      ctx.health().fail(why);
      return;
    }
    sim_ns_ += dt_ns_;
    if (terrain_ || !others_.empty()) {
      const double speed = state_.nu.head<3>().norm();
      const auto met = contact(before);
      if (met && !in_contact_) {
        ++contacts_;
        sim::Contact c;
        c.position_E_m().x(state_.eta(0));
        c.position_E_m().y(state_.eta(1));
        c.position_E_m().z(state_.eta(2));
        c.surface(*met);
        c.speed_mps(speed);
        c.count(contacts_);
        c.header().stamp_ns(start_ns_ + sim_ns_);
        contact_out_.write(c);
        spdlog::info("{}: contact {} with the {} at ({:.2f}, {:.2f}, {:.2f}) m, {:.2f} m/s", ctx.name(), contacts_, *met,
                     state_.eta(0), state_.eta(1), state_.eta(2), speed);
      }
      // One contact lasts while the hull stays at what it met: stopped there, it touches again only
      // every few steps as the propellers push it back from rest. It ends when the hull has left
      // the place by kContactLeftM.
      if (met) {
        in_contact_ = true;
        contact_at_ = state_.eta.head<3>();
      } else if (in_contact_ && (state_.eta.head<3>() - contact_at_).norm() > kContactLeftM) {
        in_contact_ = false;
      }
    }
  }
  publish(ctx);
}

bool DynamicsComponent::in_terrain(const dynamics::Vector6d& eta) const {
  for (const auto& [hull, at] : others_.posed()) {
    if (hull_->touches(eta, *hull, at)) return true;  // another vehicle's hull
  }
  if (!terrain_) return false;
  for (const auto& p : hull_->points_E_m(eta)) {
    const auto bottom = terrain_->depth_at(p.x(), p.y());
    if (bottom && p.z() > *bottom) return true;  // below the bottom, or inside what reaches above it
  }
  return false;
}

std::optional<std::string> DynamicsComponent::contact(const dynamics::Vector6d& before) {
  if (!in_terrain(state_.eta)) return std::nullopt;
  for (const auto& [hull, at] : others_.posed()) {
    if (hull_->touches(state_.eta, *hull, at)) {
      // Another hull: undo the move and stop, as at a wall.
      const auto step = state_.step;
      const auto tau = state_.tau;
      dynamics::Vector6d eta = state_.eta, nu = state_.nu;
      eta.head<3>() = before.head<3>();
      nu.head<3>().setZero();
      state_ = model_->make_state(eta, nu);
      state_.step = step;
      state_.tau = tau;
      return "hull of " + others_.name_of(hull);
    }
  }
  dynamics::Vector6d eta = state_.eta, nu = state_.nu;
  std::string surface;
  dynamics::Vector6d back_xy = eta;
  back_xy.head<2>() = before.head<2>();
  dynamics::Vector6d back_z = eta;
  back_z(2) = before(2);
  if (!in_terrain(back_xy)) {  // a wall: undo the horizontal move, stop surge and sway
    eta = back_xy;
    nu(0) = nu(1) = 0.0;
    surface = "wall";
  } else if (!in_terrain(back_z)) {  // the bottom: undo the vertical move, stop heave
    eta = back_z;
    nu(2) = 0.0;
    surface = "bottom";
  } else {  // both (or a corner): undo the move
    eta.head<3>() = before.head<3>();
    nu.head<3>().setZero();
    surface = "bottom";
  }
  const auto step = state_.step;
  const auto tau = state_.tau;
  state_ = model_->make_state(eta, nu);
  state_.step = step;
  state_.tau = tau;
  return surface;
}

namespace {

void set_vector(common::Vector3& out, const Eigen::Vector3d& v) {
  out.x(v(0));
  out.y(v(1));
  out.z(v(2));
}

}  // namespace

void DynamicsComponent::publish(Context& ctx) {
  const std::int64_t stamp = start_ns_ + sim_ns_;  // the simulated instant on the scenario clock
  sim::State s;
  const auto& e = state_.eta;
  const auto& n = state_.nu;
  set_vector(s.position_E_m(), e.head<3>());
  s.orientation().roll_rad(e(3));
  s.orientation().pitch_rad(e(4));
  s.orientation().yaw_rad(e(5));
  set_vector(s.linear_velocity_G_mps(), n.head<3>());
  set_vector(s.angular_velocity_G_radps(), n.tail<3>());
  // The paper's acceleration vector is nu_dot of eq. 2 (rates of the {G} components).
  set_vector(s.linear_accel_G_mps2(), state_.nu_dot.head<3>());
  set_vector(s.angular_accel_G_radps2(), state_.nu_dot.tail<3>());
  set_vector(s.water_current_E_mps(), params_->current_E_mps);
  s.step(state_.step);
  state_out_.write_stamped(s, stamp);
  publish_clock(ctx, stamp);
}

void DynamicsComponent::publish_clock(Context& ctx, std::int64_t stamp) {
  if (!clock_out_) return;
  system::Clock clk;
  clk.scenario_time_ns(stamp - ctx.clock().epoch_ns());
  clk.epoch_ns(ctx.clock().epoch_ns());
  clk.rate(ctx.clock().rate());
  clk.lockstep(false);
  clk.phase(system::CLOCK_RUNNING);
  clk.skipped_ns(skipped_ns_);
  clock_out_.write_stamped(clk, stamp);
}

void DynamicsComponent::shutdown() {
  if (contacts_ > 0) spdlog::info("dynamics: {} contacts with the terrain", contacts_);
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::dynamics() { return std::make_unique<DynamicsComponent>(); }

}  // namespace devre
