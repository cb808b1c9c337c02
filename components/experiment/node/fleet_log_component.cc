#include "fleet_log_component.h"

#include <opencv2/imgproc.hpp>
#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include <fstream>

#include "comms/position_report.h"
#include "devre/image/png.h"
#include "devre/runtime/scenario.h"
#include "devre/units.h"
#include "world/render.h"
#include "world/world_file.h"

namespace devre {

void FleetLogComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "output_dir", "png"});
  rate_hz_ = s.number_or("rate_hz", 10.0, {0.0, 1000.0, true});
  if (config.scenario == nullptr || config.scenario->vehicles().empty()) {
    s.fail("", "fleet_log records a fleet: the scenario has no vehicles:");
  }
  scenario_ = config.scenario->name();
  output_dir_ = s.string_or("output_dir", output_dir_of(config, scenario_));
  png_ = s.string_or("png", "fleet.png");
  world_.reset();
  if (config.scenario->world()) {
    world_ = std::make_shared<world::HeightMap>(world::load_world(*config.scenario->world()).map);
  }
  vehicles_.clear();
  for (const auto& name : config.scenario->vehicle_names()) vehicles_.push_back(Vehicle{name, {}, {}, {}, 0, {}, {}, {}, {}});
}

void FleetLogComponent::activate(Context& ctx) {
  for (auto& v : vehicles_) {
    v.truth_in = ctx.bus().reader(topics::of_vehicle(topics::kSimState, v.name), 256);
    v.nav_in = ctx.bus().reader(topics::of_vehicle(topics::kNavState, v.name), 256);
    v.map_in = ctx.bus().reader(topics::of_vehicle(topics::kLocalMap, v.name), 4);
    v.contact_in = ctx.bus().reader(topics::of_vehicle(topics::kSimContact, v.name), 16);
    v.truth.clear();
    v.nav.clear();
    v.map.reset();
    v.contacts = 0;
  }
  rx_in_ = ctx.bus().reader(topics::kAcousticRx, 64);
  fixes_.clear();
  start_ns_ = ctx.now_ns();
  active_ = true;
}

void FleetLogComponent::step(Context&) {
  const auto t_of = [this](const common::Header& h) { return ns_to_s(h.stamp_ns() - start_ns_); };
  for (auto& v : vehicles_) {
    for (const auto& s : v.truth_in.take()) {
      v.truth.push_back({t_of(s.header()), s.position_E_m().x(), s.position_E_m().y(), s.position_E_m().z()});
    }
    for (const auto& n : v.nav_in.take()) v.nav.push_back({t_of(n.header()), n.x_m(), n.y_m(), n.depth_m()});
    for (auto& m : v.map_in.take()) v.map = std::move(m);
    v.contacts += v.contact_in.take().size();
  }
  for (const auto& r : rx_in_.take()) {
    const auto fix = comms_core::decode_position(r.payload());
    if (!fix) continue;  // a message, not a position
    fixes_.push_back({t_of(r.header()), r.from_modem(), fix->x_m, fix->y_m, fix->depth_m, r.range_m()});
  }
}

void FleetLogComponent::write_png() const {
  if (!world_) return;
  world::RenderOptions o;
  o.title = scenario_ + ": the fleet's tracks (true, navigated), local maps and acoustic fixes";
  o.contour_interval_m = 1.0;
  world::MapFrame f;
  cv::Mat img = world::render_map(*world_, o, &f);
  // One colour per vehicle (BGR): its true track dark, its navigated track and map lighter.
  const cv::Scalar palette[][2] = {{{200, 90, 0}, {240, 170, 90}},   // blue
                                   {{0, 90, 220}, {90, 170, 250}},   // orange
                                   {{40, 140, 0}, {120, 210, 90}},   // green
                                   {{150, 0, 150}, {220, 120, 220}}};  // purple
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const Vehicle& v = vehicles_[k];
    const cv::Scalar dark = palette[k % 4][0], light = palette[k % 4][1];
    if (v.map) {  // occupied cells
      const auto& m = *v.map;
      world::draw_occupied(img, f, m.origin_x_m(), m.origin_y_m(), m.resolution_m(), m.size_x(), m.size_y(), m.occupancy(),
                           light);
    }
    const auto polyline = [&](const std::vector<Point>& track, const cv::Scalar& colour, int thickness) {
      std::vector<world::Vec2> points;
      for (const auto& p : track) points.emplace_back(p.x_m, p.y_m);
      world::draw_polyline(img, f, points, colour, thickness);
    };
    polyline(v.truth, dark, 4);
    polyline(v.nav, light, 2);
    for (const auto& x : fixes_) {
      if (x.vehicle != v.name) continue;
      const cv::Point2d c = f.to_px(world::Vec2(x.x_m, x.y_m));
      cv::drawMarker(img, c, cv::Scalar(0, 0, 0), cv::MARKER_TILTED_CROSS, 14, 3, cv::LINE_AA);
      cv::drawMarker(img, c, dark, cv::MARKER_TILTED_CROSS, 12, 2, cv::LINE_AA);
    }
    legend.push_back({v.name + ": true track (simulator)", dark});
    legend.push_back({v.name + ": navigated track, local map", light});
  }
  legend.push_back({"x: acoustic fix at the surface station", cv::Scalar(0, 0, 0)});
  world::draw_legend(img, f, legend, 330);
  image::write_png(output_dir_ / png_, img);
}

void FleetLogComponent::shutdown() {
  if (!active_) return;
  active_ = false;
  std::filesystem::create_directories(output_dir_);
  {
    std::ofstream out(output_dir_ / "truth.csv");
    out << "t_s,vehicle,x_m,y_m,z_m\n";
    char line[160];
    for (const auto& v : vehicles_) {
      for (const auto& p : v.truth) {
        std::snprintf(line, sizeof line, "%.3f,%s,%.4f,%.4f,%.4f\n", p.t_s, v.name.c_str(), p.x_m, p.y_m, p.z_m);
        out << line;
      }
    }
  }
  {
    std::ofstream out(output_dir_ / "fixes.csv");
    out << "t_s,vehicle,x_m,y_m,depth_m,range_m\n";
    char line[160];
    for (const auto& x : fixes_) {
      std::snprintf(line, sizeof line, "%.3f,%s,%.2f,%.2f,%.2f,%.2f\n", x.t_s, x.vehicle.c_str(), x.x_m, x.y_m, x.depth_m,
                    x.range_m);
      out << line;
    }
  }
  write_png();
  std::string contacts;
  for (const auto& v : vehicles_) contacts += (contacts.empty() ? "" : ", ") + v.name + " " + std::to_string(v.contacts);
  spdlog::info("fleet_log: {} vehicles, {} acoustic fixes, contacts: {}; wrote {}", vehicles_.size(), fixes_.size(),
               contacts, (output_dir_ / png_).string());
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::fleet_log() { return std::make_unique<FleetLogComponent>(); }

}  // namespace devre
