#include "track_log_component.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>

#include "devre/image/png.h"
#include "devre/runtime/scenario.h"
#include "experiment/plot.h"

namespace devre {
namespace {

constexpr double kDeg = 180.0 / M_PI;
constexpr std::size_t kTruthKept = 64;

// Heading in [0, 360) from yaw in radians.
double heading_of(double yaw_rad) {
  const double h = std::fmod(yaw_rad * kDeg, 360.0);
  return h < 0.0 ? h + 360.0 : h;
}

// Interpolates between two truth samples; headings the short way round.
TrackLogComponent::Truth lerp(const TrackLogComponent::Truth& a, const TrackLogComponent::Truth& b, std::int64_t t) {
  const double f = b.stamp_ns == a.stamp_ns ? 0.0 : static_cast<double>(t - a.stamp_ns) / static_cast<double>(b.stamp_ns - a.stamp_ns);
  auto mix = [f](double x, double y) { return x + f * (y - x); };
  const double dh = std::remainder(b.heading_deg - a.heading_deg, 360.0);
  return {t,
          mix(a.x_m, b.x_m),
          mix(a.y_m, b.y_m),
          mix(a.depth_m, b.depth_m),
          heading_of((a.heading_deg + f * dh) / kDeg),
          mix(a.yaw_rate_degps, b.yaw_rate_degps),
          mix(a.speed_mps, b.speed_mps)};
}

}  // namespace

void TrackLogComponent::configure(const ComponentConfig& config) {
  const ConfigNode& s = config.section;
  s.allow_keys({"rate_hz", "output_dir"});
  rate_hz_ = s.number_or("rate_hz", 20.0, {0.0, 1000.0, true});
  scenario_ = config.scenario != nullptr ? config.scenario->name() : "experiment";
  output_dir_ = s.string_or("output_dir", "out/" + scenario_);
}

void TrackLogComponent::activate(Context& ctx) {
  nav_in_ = ctx.bus().reader(topics::kNavState, 256);
  setpoint_in_ = ctx.bus().reader(topics::kSetpoint, 64);
  truth_in_ = ctx.bus().reader(topics::kSimState, 256);
  events_in_ = ctx.bus().reader(topics::kMissionEvents, 64);
  events_.clear();
  behaviors_in_ = ctx.bus().reader(topics::kBehaviorStatus, 64);
  behavior_rows_.clear();
  start_ns_ = ctx.now_ns();
  rows_.clear();
}

void TrackLogComponent::step(Context&) {
  for (const auto& s : setpoint_in_.take()) {
    sp_heading_ = s.heading_active() ? std::optional(s.heading_deg()) : std::nullopt;
    sp_depth_ = s.depth_active() ? std::optional(s.depth_m()) : std::nullopt;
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
  for (const auto& e : events_in_.take()) {
    events_.push_back({ns_to_s(e.header().stamp_ns() - start_ns_), static_cast<int>(e.kind()), e.task_id(), e.detail()});
  }
  for (const auto& t : truth_in_.take()) {
    const auto& v = t.linear_velocity_G_mps();
    truth_.push_back({t.header().stamp_ns(), t.position_E_m().x(), t.position_E_m().y(), t.position_E_m().z(),
                      heading_of(t.orientation().yaw_rad()), t.angular_velocity_G_radps().z() * kDeg, v.x()});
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

void TrackLogComponent::shutdown() {
  try {
    settle(true);
    write(rows_);
    spdlog::info("track_log: {} samples -> {}/track.csv, heading.png, track.png", rows_.size(), output_dir_.string());
  } catch (const std::exception& e) {
    spdlog::error("track_log: cannot write {}: {}", output_dir_.string(), e.what());
  }
  nav_in_.reset();
  setpoint_in_.reset();
  truth_in_.reset();
  events_in_.reset();
  behaviors_in_.reset();
}

}  // namespace devre
