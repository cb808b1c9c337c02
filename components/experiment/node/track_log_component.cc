#include "track_log_component.h"

#include <opencv2/imgproc.hpp>
#include "devre/builtin.h"
#include "devre/runtime/log.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>

#include "devre/image/png.h"
#include "devre/runtime/scenario.h"
#include "devre/units.h"
#include "execution/mission.h"
#include "experiment/plot.h"
#include "scenario_mission.h"
#include "world/render.h"
#include "world/world_file.h"

namespace devre {
namespace {

constexpr std::size_t kTruthKept = 64;

// Heading in [0, 360) from yaw in radians.
double heading_of(double yaw_rad) { return wrap_360_deg(rad_to_deg(yaw_rad)); }

// Interpolates between two truth samples; headings the short way round.
TrackLogComponent::Truth lerp(const TrackLogComponent::Truth& a, const TrackLogComponent::Truth& b, std::int64_t t) {
  const double f = b.stamp_ns == a.stamp_ns ? 0.0 : static_cast<double>(t - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  auto mix = [f](double x, double y) { return x + f * (y - x); };
  const double dh = wrap_180_deg(b.heading_deg - a.heading_deg);
  return {t,
          mix(a.x_m, b.x_m),
          mix(a.y_m, b.y_m),
          mix(a.depth_m, b.depth_m),
          wrap_360_deg(a.heading_deg + f * dh),
          mix(a.yaw_rate_degps, b.yaw_rate_degps),
          mix(a.speed_mps, b.speed_mps)};
}

// The rows' tracks in {E}: true (where the truth is known) and navigated.
std::vector<world::Vec2> truth_track(const std::vector<TrackLogComponent::Row>& rows) {
  std::vector<world::Vec2> out;
  for (const auto& r : rows) {
    if (r.truth) out.emplace_back(r.truth->x_m, r.truth->y_m);
  }
  return out;
}
std::vector<world::Vec2> nav_track(const std::vector<TrackLogComponent::Row>& rows) {
  std::vector<world::Vec2> out;
  for (const auto& r : rows) out.emplace_back(r.nav[0], r.nav[1]);
  return out;
}

}  // namespace

void TrackLogComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "output_dir", "map_png", "faults_png"});
  rate_hz_ = s.number_or("rate_hz", 20.0, {0.0, 1000.0, true});
  scenario_ = config.scenario != nullptr ? config.scenario->name() : "experiment";
  output_dir_ = s.string_or("output_dir", output_dir_of(config, scenario_));
  map_png_ = s.string_or("map_png", "map.png");
  faults_png_ = s.string_or("faults_png", "");
  world_.reset();
  waypoints_.clear();
  if (config.scenario != nullptr && config.scenario->world()) {
    world_ = std::make_shared<world::HeightMap>(world::load_world(*config.scenario->world()).map);
  }
  if (config.scenario != nullptr && config.scenario->mission_of(config)) {
    // The mission's waypoints in 3D, in order: a dive or a surfacing happens where the vehicle is.
    const auto m = load_scenario_mission(config);
    double x = 0, y = 0;
    bool known = false;
    int n = 0;
    for (const auto& t : m.tasks) {
      double depth = t.depth_m;
      if (std::isfinite(t.x_m)) {
        x = t.x_m, y = t.y_m, known = true;
      } else if (t.kind == execution_core::TaskKind::kSurface) {
        depth = 0.0;
      } else if (t.kind != execution_core::TaskKind::kDive) {
        continue;
      }
      if (!known || !std::isfinite(depth)) continue;
      waypoints_.push_back({fmt::format("{} ({:g}, {:g}, {:g})", ++n, x, y, depth), x, y});
    }
  }
}

void TrackLogComponent::activate(Context& ctx) {
  nav_in_ = ctx.bus().reader(topics::kNavState, 256);
  setpoint_in_ = ctx.bus().reader(topics::kSetpoint, 64);
  truth_in_ = ctx.bus().reader(topics::kSimState, 256);
  events_in_ = ctx.bus().reader(topics::kMissionEvents, 64);
  events_.clear();
  behaviors_in_ = ctx.bus().reader(topics::kBehaviorStatus, 64);
  behavior_rows_.clear();
  if (world_) map_in_ = ctx.bus().reader(topics::kLocalMap, 4);
  local_map_.reset();
  faults_.reset();
  levels_.clear();
  if (!faults_png_.empty()) {
    faults_in_ = ctx.bus().reader(topics::kFaults, 16);
    safety_in_ = ctx.bus().reader(topics::kSafetyStatus, 256);
  }
  start_ns_ = ctx.now_ns();
  epoch_ns_ = ctx.clock().epoch_ns();
  rows_.clear();
}

void TrackLogComponent::step(Context&) {
  for (const auto& s : setpoint_in_.take()) {
    sp_heading_ = s.heading_active() ? std::optional(s.heading_deg()) : std::nullopt;
    sp_depth_ = s.depth_active() ? std::optional(s.depth_m()) : std::nullopt;
  }
  if (world_) {
    for (auto& m : map_in_.take()) local_map_ = std::move(m);
  }
  for (const auto& st : behaviors_in_.take()) {
    const double t = ns_to_s(st.header().stamp_ns() - start_ns_);
    for (const auto& b : st.behaviors()) {
      const auto& c = b.contribution();
      const auto axis = [](bool active, double v) { return active ? fmt::format("{:.4f}", v) : std::string(); };
      behavior_rows_.push_back(fmt::format("{:.3f},{},{},{:.4f},{},{},{}", t, b.name(), b.enabled() ? 1 : 0, b.activation(),
                                           axis(c.heading_active(), c.heading_deg()), axis(c.depth_active(), c.depth_m()),
                                           axis(c.surge_active(), c.surge_mps())));
    }
  }
  if (!faults_png_.empty()) {
    for (auto& f : faults_in_.take()) {
      if (!faults_ || f.header().stamp_ns() > faults_->header().stamp_ns()) faults_ = std::move(f);
    }
    for (const auto& st : safety_in_.take()) {
      const int level = static_cast<int>(st.level());
      if (levels_.empty() || levels_.back().level != level) {
        levels_.push_back({ns_to_s(st.header().stamp_ns() - start_ns_), level});
      }
    }
  }
  for (const auto& e : events_in_.take()) {
    events_.push_back({ns_to_s(e.header().stamp_ns() - start_ns_), static_cast<int>(e.kind()), e.task_id(), e.detail()});
  }
  for (const auto& t : truth_in_.take()) {
    const auto& v = t.linear_velocity_G_mps();
    truth_.push_back({t.header().stamp_ns(), t.position_E_m().x(), t.position_E_m().y(), t.position_E_m().z(),
                      heading_of(t.orientation().yaw_rad()), rad_to_deg(t.angular_velocity_G_radps().z()), v.x()});
    if (truth_.size() > kTruthKept) truth_.pop_front();
    any_truth_ = true;
  }
  for (const auto& n : nav_in_.take()) {
    Row r{ns_to_s(n.header().stamp_ns() - start_ns_),
          {n.x_m(), n.y_m(), n.depth_m(), n.heading_deg(), n.yaw_rate_degps(), n.speed_mps()},
          std::nullopt, sp_heading_, sp_depth_};
    pending_.push_back({n.header().stamp_ns(), r});
  }
  settle(false);
}

// A nav sample gets its truth once a sim/state sample at or after its stamp has arrived (or, at
// the end, the latest one).
void TrackLogComponent::settle(bool final) {
  while (!pending_.empty()) {
    Pending& p = pending_.front();
    if (any_truth_ && !truth_.empty()) {
      if (truth_.back().stamp_ns < p.stamp_ns && !final) break;  // its truth is yet to come
      const Truth* before = nullptr;
      const Truth* after = nullptr;
      for (const auto& t : truth_) {
        if (t.stamp_ns <= p.stamp_ns) before = &t;
        if (t.stamp_ns >= p.stamp_ns && after == nullptr) after = &t;
      }
      if (before != nullptr && after != nullptr) p.row.truth = lerp(*before, *after, p.stamp_ns);
      else if (before != nullptr && final) p.row.truth = *before;
    }
    rows_.push_back(p.row);
    pending_.pop_front();
  }
}

void TrackLogComponent::write(const std::vector<Row>& rows) const {
  std::filesystem::create_directories(output_dir_);
  std::ofstream out(output_dir_ / "track.csv");
  out.precision(10);
  out << "t_s,nav_x_m,nav_y_m,nav_depth_m,nav_heading_deg,nav_yaw_rate_degps,nav_speed_mps,"
         "true_x_m,true_y_m,true_depth_m,true_heading_deg,true_yaw_rate_degps,true_speed_mps,"
         "setpoint_heading_deg,setpoint_depth_m\n";
  for (const auto& r : rows) {
    out << r.t_s;
    for (double v : r.nav) out << ',' << v;
    if (r.truth) {
      const Truth& t = *r.truth;
      out << ',' << t.x_m << ',' << t.y_m << ',' << t.depth_m << ',' << t.heading_deg << ',' << t.yaw_rate_degps << ','
          << t.speed_mps;
    } else {
      out << ",,,,,,";
    }
    out << ',';
    if (r.setpoint_heading_deg) out << *r.setpoint_heading_deg;
    out << ',';
    if (r.setpoint_depth_m) out << *r.setpoint_depth_m;
    out << '\n';
  }

  std::ofstream ev(output_dir_ / "events.csv");
  ev << "t_s,kind,task_id,detail\n";
  for (const auto& e : events_) ev << e.t_s << ',' << e.kind << ',' << e.task_id << ",\"" << e.detail << "\"\n";
  std::ofstream bh(output_dir_ / "behaviors.csv");
  bh << "t_s,name,enabled,activation,heading_deg,depth_m,surge_mps\n";
  for (const auto& row : behavior_rows_) bh << row << '\n';

  plot::Series truth{"true heading", cv::Scalar(200, 120, 30), {}, false, false};
  plot::Series nav{"navigation heading", cv::Scalar(40, 160, 40), {}, false, false};
  plot::Series sp{"set point", cv::Scalar(30, 30, 220), {}, true, false};
  plot::Series true_xy{"true track", cv::Scalar(200, 120, 30), {}, false, false};
  plot::Series nav_xy{"navigation track", cv::Scalar(40, 160, 40), {}, false, false};
  for (const auto& r : rows) {
    nav.points.emplace_back(r.t_s, r.nav[3]);
    nav_xy.points.emplace_back(r.nav[1], r.nav[0]);  // east right, north up
    if (r.truth) {
      truth.points.emplace_back(r.t_s, r.truth->heading_deg);
      true_xy.points.emplace_back(r.truth->y_m, r.truth->x_m);
    }
    if (r.setpoint_heading_deg) sp.points.emplace_back(r.t_s, *r.setpoint_heading_deg);
  }
  // Continuous lines across north: each heading series unwrapped, starting within half a turn
  // of the first set point (or of 180 deg without one).
  const double centre = sp.points.empty() ? 180.0 : sp.points.front().y;
  for (plot::Series* series : {&truth, &nav}) {
    auto& pts = series->points;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      if (i == 0) pts[i].y = centre + std::remainder(pts[i].y - centre, 360.0);
      else pts[i].y = pts[i - 1].y + std::remainder(pts[i].y - pts[i - 1].y, 360.0);
    }
  }
  plot::Options o;
  o.title = scenario_ + ": heading";
  o.y_label = "heading [deg]";
  image::write_png(output_dir_ / "heading.png", plot::time_series({truth, nav, sp}, o));
  plot::Options xy;
  xy.title = scenario_ + ": track (north up)";
  xy.x_label = "east [m]";
  xy.y_label = "north [m]";
  xy.width = 900;
  xy.height = 900;
  image::write_png(output_dir_ / "track.png", plot::time_series({true_xy, nav_xy}, xy));
}

void TrackLogComponent::write_map(const std::vector<Row>& rows) const {
  world::RenderOptions o;
  o.title = scenario_ + ": world, local map from the sonar, track navigated and true, waypoints";
  o.contour_interval_m = 1.0;
  world::MapFrame f;
  cv::Mat img = world::render_map(*world_, o, &f);
  const cv::Scalar truth_colour(230, 120, 0), nav_colour(0, 170, 0), waypoint_colour(0, 0, 220), map_colour(160, 0, 160);
  if (local_map_) {  // occupied cells of the map the vehicle built
    const auto& m = *local_map_;
    world::draw_occupied(img, f, m.origin_x_m(), m.origin_y_m(), m.resolution_m(), m.size_x(), m.size_y(), m.occupancy(),
                         map_colour);
  }
  world::draw_polyline(img, f, truth_track(rows), truth_colour, 5);
  world::draw_polyline(img, f, nav_track(rows), nav_colour, 2);
  // Waypoints: one circle per place, its points (in order) beside it.
  std::vector<std::pair<world::Vec2, std::vector<std::string>>> places;
  for (const auto& w : waypoints_) {
    const world::Vec2 p(w.x_m, w.y_m);
    auto it = std::find_if(places.begin(), places.end(), [&](const auto& q) { return (q.first - p).norm() < 0.5; });
    if (it == places.end()) places.push_back({p, {w.label}});
    else it->second.push_back(w.label);
  }
  for (const auto& [p, labels] : places) {  // a circle, its points (in order) stacked below it
    const cv::Point2d c = f.to_px(p);
    cv::circle(img, c, 8, waypoint_colour, 2, cv::LINE_AA);
    int line_y = static_cast<int>(c.y) + 28;
    for (const auto& label : labels) {
      const cv::Size size = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, nullptr);
      const cv::Point at(static_cast<int>(c.x) - size.width / 2, line_y);
      cv::rectangle(img, cv::Rect(at.x - 3, at.y - size.height - 4, size.width + 6, size.height + 8), cv::Scalar(255, 255, 255),
                    cv::FILLED);
      cv::putText(img, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, waypoint_colour, 1, cv::LINE_AA);
      line_y += size.height + 8;
    }
  }
  // Legend, on white, at the top left of the map area.
  world::draw_legend(img, f,
                     {{"true track (simulator)", truth_colour},
                      {"navigated track (vehicle)", nav_colour},
                      {"waypoints (x, y, depth)", waypoint_colour},
                      {"local map from the sonar: occupied", map_colour}});
  image::write_png(output_dir_ / map_png_, img);
}

void TrackLogComponent::write_faults(const std::vector<Row>& rows) const {
  const double end_s = rows.empty() ? 1.0 : rows.back().t_s;
  // The faults, each a band on the depth and level panels, in the colour of its device.
  const cv::Scalar palette[] = {{0, 140, 255}, {200, 0, 200}, {0, 200, 200}, {255, 100, 0}, {0, 0, 230}, {120, 120, 0}};
  std::map<std::string, cv::Scalar> colour_of;
  std::vector<plot::Band> bands;
  std::ofstream csv(output_dir_ / "faults.csv");
  csv << "device,kind,from_s,to_s,origin\n";
  if (faults_) {
    for (const auto& f : faults_->faults()) {
      const auto c = colour_of.try_emplace(f.device(), palette[colour_of.size() % std::size(palette)]).first->second;
      // On the rows' time axis (from this log's start; fault times count from the clock's start).
      const double from = ns_to_s(f.start_ns() + epoch_ns_ - start_ns_);
      const double to =
          f.end_ns() == std::numeric_limits<std::int64_t>::max() ? end_s : ns_to_s(f.end_ns() + epoch_ns_ - start_ns_);
      bands.push_back({from, to, f.device() + " " + f.kind(), c});
      csv << f.device() << ',' << f.kind() << ',' << ns_to_s(f.start_ns()) << ',';  // scenario times
      if (f.end_ns() != std::numeric_limits<std::int64_t>::max()) csv << ns_to_s(f.end_ns());
      csv << ',' << f.origin() << '\n';
    }
  }
  const int width = 1200;
  plot::Series true_depth{"true depth", cv::Scalar(200, 120, 30), {}, false, false};
  plot::Series nav_depth{"navigation depth", cv::Scalar(40, 160, 40), {}, false, false};
  for (const auto& r : rows) {
    nav_depth.points.emplace_back(r.t_s, r.nav[2]);
    if (r.truth) true_depth.points.emplace_back(r.t_s, r.truth->depth_m);
  }
  plot::Options d;
  d.title = scenario_ + ": depth, with the faults in force shaded";
  d.y_label = "depth [m]";
  d.invert_y = true;
  d.width = width;
  d.height = 420;
  d.bands = bands;
  d.fixed_x = true;
  d.x_min = 0.0;
  d.x_max = end_s;
  plot::Series level{"safety level", cv::Scalar(30, 30, 220), {}, true, false};
  for (const auto& l : levels_) level.points.emplace_back(l.t_s, l.level);
  if (!level.points.empty()) level.points.emplace_back(end_s, level.points.back().y);
  plot::Options lv = d;
  lv.title = "safety supervisor's level";
  lv.y_label = "level: 0 OK, 1 WARN, 2 ABORT, 3 EMERGENCY";
  lv.invert_y = false;
  lv.height = 260;
  lv.fixed_y = true;
  lv.y_min = -0.3;
  lv.y_max = 3.3;
  std::vector<cv::Mat> panels;
  if (world_) {  // the track on the world, scaled to the figure's width
    world::RenderOptions o;
    o.title = scenario_ + ": track navigated (green) and true (blue)";
    o.contour_interval_m = 1.0;
    world::MapFrame f;
    cv::Mat img = world::render_map(*world_, o, &f);
    world::draw_polyline(img, f, truth_track(rows), cv::Scalar(230, 120, 0), 4);
    world::draw_polyline(img, f, nav_track(rows), cv::Scalar(0, 170, 0), 2);
    cv::Mat scaled;
    cv::resize(img, scaled, cv::Size(width, std::max(1, img.rows * width / std::max(1, img.cols))), 0, 0, cv::INTER_AREA);
    panels.push_back(scaled);
  }
  panels.push_back(plot::time_series({true_depth, nav_depth}, d));
  panels.push_back(plot::time_series({level}, lv));
  cv::Mat figure;
  cv::vconcat(panels, figure);
  image::write_png(output_dir_ / faults_png_, figure);
}

void TrackLogComponent::shutdown() {
  try {
    settle(true);
    write(rows_);
    if (world_) write_map(rows_);
    if (!faults_png_.empty()) write_faults(rows_);
    spdlog::info("track_log: {} samples -> {}/track.csv, heading.png, track.png{}{}", rows_.size(), output_dir_.string(),
                 world_ ? ", " + map_png_ : "", faults_png_.empty() ? "" : ", faults.csv, " + faults_png_);
  } catch (const std::exception& e) {
    spdlog::error("track_log: cannot write {}: {}", output_dir_.string(), e.what());
  }
}

// The kind's factory (devre/builtin.h).
std::unique_ptr<Component> builtin::track_log() { return std::make_unique<TrackLogComponent>(); }

}  // namespace devre
