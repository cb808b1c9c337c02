#include "mapper_component.h"

#include "devre/builtin.h"

#include "devre/runtime/log.h"

#include <fstream>

#include <cmath>

#include "devre/image/png.h"
#include "devre/runtime/scenario.h"
#include "devre/units.h"

namespace devre {
namespace {

constexpr std::int64_t kPoseHistoryNs = 5'000'000'000;
constexpr double kTrackSpacingM = 0.2;

bool finite3(const common::Vector3& v) {
  return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z());
}

}  // namespace

void MapperComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "publish_rate_hz", "resolution_m", "size_m", "centre_m", "log_odds",
                "max_vertical", "min_depth_m", "max_pose_age_s", "output_dir", "png_period_s", "title", "echo_gate"});
  rate_hz_ = s.number_or("rate_hz", 10.0, {0.0, 1000.0, true});
  publish_rate_hz_ = s.number_or("publish_rate_hz", 1.0, {0.0, 100.0, true});
  resolution_m_ = s.number_or("resolution_m", 0.25, {0.01, 10.0});
  if (s.has("size_m")) {
    const auto v = s.numbers("size_m", 2, {0.0, 10000.0, true});
    size_m_ = {v[0], v[1]};
    const double cells = std::ceil(v[0] / resolution_m_) * std::ceil(v[1] / resolution_m_);
    if (cells > 16e6)
      s.fail("size_m", "more than 16 million cells at resolution_m " + std::to_string(resolution_m_));
  }
  if (s.has("centre_m")) {
    const auto v = s.numbers("centre_m", 2);
    centre_m_ = Eigen::Vector2d(v[0], v[1]);
  }
  log_odds_ = world::LogOddsParams{};
  if (auto l = s.find("log_odds")) {
    l->allow_keys({"hit", "miss", "min", "max", "thickness_m", "no_echo_is_free", "free_confidence"});
    log_odds_.hit = l->number_or("hit", log_odds_.hit, Range::positive());
    log_odds_.miss = l->number_or("miss", log_odds_.miss, {-1e9, 0.0});
    if (!(log_odds_.miss < 0.0)) l->fail("miss", "must be < 0");
    log_odds_.min = l->number_or("min", log_odds_.min, {-1e9, 0.0});
    if (!(log_odds_.min < 0.0)) l->fail("min", "must be < 0");
    log_odds_.max = l->number_or("max", log_odds_.max, Range::positive());
    log_odds_.thickness_m = l->number_or("thickness_m", 0.0, Range::at_least(0.0));
    log_odds_.no_echo_is_free = l->boolean_or("no_echo_is_free", true);
    log_odds_.free_confidence = l->number_or("free_confidence", log_odds_.free_confidence, {0.0, 1.0, true});
  }
  echo_gate_ = sensors::EchoGateParams{};
  if (auto g = s.find("echo_gate")) echo_gate_ = sensors::EchoGateParams::from_config(*g);
  max_vertical_ = s.number_or("max_vertical", 0.7, Range::between(0.0, 1.0));
  min_depth_m_ = s.number_or("min_depth_m", 0.5, Range::between(-100.0, 1000.0));
  max_pose_age_ns_ = s_to_ns(s.number_or("max_pose_age_s", 0.5, Range::positive()));
  output_dir_ = s.string_or("output_dir", output_dir_of(config, "mapper"));
  png_period_s_ = s.number_or("png_period_s", 10.0, Range::at_least(0.0));
  title_ = s.string_or("title", (config.scenario != nullptr ? config.scenario->name() : std::string("mapper")) + (config.vehicle.empty() ? "" : " " + config.vehicle) + ": local map from sonar and navigation");
}

void MapperComponent::activate(Context& ctx) {
  sonar_in_ = ctx.bus().reader(topics::kSonar, 512);
  nav_in_ = ctx.bus().reader(topics::kNavState, 256);
  map_out_ = ctx.bus().writer(topics::kLocalMap, ctx.identity());
  grid_.reset();
  gates_.clear();
  if (centre_m_) grid_ = world::OccupancyGrid::centred(*centre_m_, size_m_, resolution_m_, log_odds_);
  poses_.clear();
  track_.clear();
  unplaced_ = 0;
  const std::int64_t now = ctx.now_ns();
  next_publish_ns_ = now;
  next_png_ns_ = now + s_to_ns(png_period_s_);
}

const MapperComponent::NavPose* MapperComponent::pose_at(std::int64_t stamp_ns) const {
  const NavPose* best = nullptr;
  std::int64_t best_dt = max_pose_age_ns_;
  for (const auto& p : poses_) {
    const std::int64_t dt = std::abs(p.stamp_ns - stamp_ns);
    if (dt <= best_dt) {
      best_dt = dt;
      best = &p;
    }
  }
  return best;
}

void MapperComponent::step(Context& ctx) {
  for (const auto& n : nav_in_.take()) {
    if (!std::isfinite(n.x_m()) || !std::isfinite(n.y_m()) || !std::isfinite(n.depth_m()) ||
        !std::isfinite(n.heading_deg())) {
      ctx.reject(std::string(topics::kNavState.info.name), "x_m/y_m/depth_m/heading_deg", "not finite");
      continue;
    }
    const NavPose p{n.header().stamp_ns(), {n.x_m(), n.y_m()}, n.depth_m(), deg_to_rad(n.heading_deg())};
    if (!grid_) {
      grid_ = world::OccupancyGrid::centred(p.position_E_m, size_m_, resolution_m_, log_odds_);
      spdlog::info("{}: local map {} x {} cells of {} m centred on ({:.1f}, {:.1f})", ctx.name(),
                   grid_->size_x(), grid_->size_y(), resolution_m_, p.position_E_m.x(), p.position_E_m.y());
    }
    if (track_.empty() || (track_.back() - p.position_E_m).norm() >= kTrackSpacingM)
      track_.push_back(p.position_E_m);
    poses_.push_back(p);
  }
  while (!poses_.empty() && poses_.back().stamp_ns - poses_.front().stamp_ns > kPoseHistoryNs)
    poses_.pop_front();

  const std::string sonar_topic(topics::kSonar.info.name);
  for (const auto& r : sonar_in_.take()) {
    const bool echo = r.status() == sensors::RANGE_ECHO;
    if (!finite3(r.mount_G_m()) || !finite3(r.axis_G())) {
      ctx.reject(sonar_topic, "mount_G_m/axis_G", "not finite");
      continue;
    }
    if (!(r.aperture_deg() > 0.0 && r.aperture_deg() < 180.0)) {
      ctx.reject(sonar_topic, "aperture_deg", "outside (0, 180)");
      continue;
    }
    if (!(std::isfinite(r.max_range_m()) && r.max_range_m() > 0.0) || (echo && !std::isfinite(r.range_m()))) {
      ctx.reject(sonar_topic, "range_m/max_range_m", "not finite or max_range_m <= 0");
      continue;
    }
    // A multipath glitch (an echo far beyond the transducer's recent ones) would clear the wall's
    // cells and mark water behind it: held back and counted.
    if (echo) {
      auto gate = gates_.try_emplace(r.transducer(), echo_gate_).first;
      if (!gate->second.accept(static_cast<double>(r.header().stamp_ns()) * 1e-9, r.range_m())) {
        ctx.reject(sonar_topic, "range_m", "suspected multipath glitch (echo_gate)");
        continue;
      }
    }
    if (!grid_) continue;
    const NavPose* pose = pose_at(r.header().stamp_ns());
    if (pose == nullptr) {
      if (unplaced_++ == 0)
        spdlog::warn("{}: a sonar reading with no navigation sample near its stamp", ctx.name());
      continue;
    }
    if (pose->depth_m < min_depth_m_) continue;
    world::BeamInput in;
    in.echo = echo;
    in.blanked = r.status() == sensors::RANGE_BLANKED;
    in.range_m = r.range_m();
    in.max_range_m = r.max_range_m();
    in.aperture_deg = r.aperture_deg();
    in.mount_G_m = {r.mount_G_m().x(), r.mount_G_m().y(), r.mount_G_m().z()};
    in.axis_G = {r.axis_G().x(), r.axis_G().y(), r.axis_G().z()};
    if (in.axis_G.norm() < 1e-9) {
      ctx.reject(sonar_topic, "axis_G", "zero vector");
      continue;
    }
    if (const auto beam = world::beam_in_plane(in, pose->position_E_m, pose->heading_rad, max_vertical_)) {
      grid_->update(*beam);
    }
  }

  const std::int64_t now = ctx.now_ns();
  if (grid_ && now >= next_publish_ns_) {
    publish(ctx);
    next_publish_ns_ += s_to_ns(1.0 / publish_rate_hz_);
    if (next_publish_ns_ <= now) next_publish_ns_ = now + s_to_ns(1.0 / publish_rate_hz_);
  }
  if (png_period_s_ > 0.0 && now >= next_png_ns_) {
    next_png_ns_ = now + s_to_ns(png_period_s_);
    try {
      write_png();
    } catch (const std::exception& e) {
      ctx.error(std::string("cannot write local_map.png: ") + e.what());
    }
  }
}

void MapperComponent::publish(Context& ctx) {
  (void)ctx;
  world::LocalMap m;
  m.resolution_m(grid_->resolution_m());
  m.origin_x_m(grid_->origin_E_m().x());
  m.origin_y_m(grid_->origin_E_m().y());
  m.size_x(static_cast<std::uint32_t>(grid_->size_x()));
  m.size_y(static_cast<std::uint32_t>(grid_->size_y()));
  m.occupancy(grid_->occupancy());
  map_out_.write(m);
}

std::optional<std::filesystem::path> MapperComponent::write_png() const {
  if (!grid_) return std::nullopt;
  std::filesystem::create_directories(output_dir_);
  const auto png = output_dir_ / "local_map.png";
  const auto tmp = output_dir_ / "local_map.tmp.png";
  image::write_png(tmp, grid_->render(track_, title_));
  std::filesystem::rename(tmp, png);  // a viewer never sees half a file
  return png;
}

void MapperComponent::write_csv() const {
  std::ofstream out(output_dir_ / "local_map.csv");
  out << "x_m,y_m,occupancy\n";  // the centre of every known cell, 0 free .. 100 occupied
  const auto occ = grid_->occupancy();
  const double r = grid_->resolution_m();
  for (int i = 0; i < grid_->size_x(); ++i) {
    for (int j = 0; j < grid_->size_y(); ++j) {
      const std::uint8_t o = occ[static_cast<std::size_t>(i) * static_cast<std::size_t>(grid_->size_y()) + static_cast<std::size_t>(j)];
      if (o == 255) continue;
      out << grid_->origin_E_m().x() + (i + 0.5) * r << ',' << grid_->origin_E_m().y() + (j + 0.5) * r << ',' << int(o) << '\n';
    }
  }
}

void MapperComponent::shutdown() {
  sensors::GateTally tally;
  for (const auto& [transducer, gate] : gates_) tally.add(gate);
  if (tally.held_back > 0) {
    spdlog::info("mapper: held back {} echoes as multipath glitches, {} passed", tally.held_back, tally.passed);
  }
  try {
    if (const auto png = write_png()) {
      write_csv();
      spdlog::info("mapper: {} sonar beams, {} cells known -> {}", grid_->beams(), grid_->known_cells(),
                   png->string());
    } else {
      spdlog::warn("mapper: no navigation received, no local map written");
    }
  } catch (const std::exception& e) {
    spdlog::error("mapper: cannot write {}: {}", output_dir_.string(), e.what());
  }
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::mapper() { return std::make_unique<MapperComponent>(); }

}  // namespace devre
