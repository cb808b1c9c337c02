#pragma once
// track_log: records what the vehicle did against what navigation believed and what it was asked,
// for post-mission study and for tests of the control loops.
//
//   reads   nav/state, control/setpoint, sim/state (the truth: virtual runs only),
//           mission/events, control/behavior_status, map/local, system/faults, safety/status
//   writes  at shutdown, in output_dir: track.csv, one row per nav/state sample:
//             t_s, nav_x_m, nav_y_m, nav_depth_m, nav_heading_deg, nav_yaw_rate_degps, nav_speed_mps,
//             true_x_m, true_y_m, true_depth_m, true_heading_deg, true_yaw_rate_degps, true_speed_mps,
//             setpoint_heading_deg, setpoint_depth_m
//           (the truth interpolated at the navigation sample's stamp from the sim/state samples on
//           either side; empty without sim/state; set points empty while inactive), and
//           heading.png (heading against time: truth, navigation, set point) and track.png (the
//           XY track, true and as navigated), events.csv (t_s, kind, task_id, detail: each
//           mission/events sample) and behaviors.csv (t_s, name, enabled, activation,
//           heading_deg, depth_m, surge_mps: each behaviour of each control/behavior_status
//           sample, with the set point it proposes, empty on an axis it leaves alone)
//           With a world in the scenario, also map.png (the paper's Fig. 7c/7d view): the
//           world's depth and contour lines, the local map's occupied cells (map/local, the
//           latest), the track as navigated and as simulated, and the mission's waypoints.
//           With faults_png, that figure too (docs/SAFETY.md): the track on the world, depth
//           against time (truth and navigation), the faults' intervals shaded, and the safety
//           supervisor's level against time; and faults.csv (device, kind, from_s, to_s, origin).
//   params  rate_hz     [Hz], default 20
//           output_dir  default out/<scenario name>
//           map_png     the name of that figure, default map.png
//           faults_png  the name of the faults figure, default none

#include <deque>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <memory>

#include "devre/runtime/node.h"
#include "world/height_map.h"

namespace devre {

class TrackLogComponent final : public Component {
  DEVRE_NODE_HOOKS;
  struct Truth {
    std::int64_t stamp_ns;
    double x_m, y_m, depth_m, heading_deg, yaw_rate_degps, speed_mps;
  };
  struct Row {
    double t_s;
    double nav[6];  // x, y, depth, heading, yaw rate, speed
    std::optional<Truth> truth;
    std::optional<double> setpoint_heading_deg, setpoint_depth_m;
  };
  void shutdown() override;

  // Writes track.csv, heading.png and track.png into output_dir.
  void write(const std::vector<Row>& rows) const;

 private:
  struct Pending {
    std::int64_t stamp_ns;
    Row row;
  };
  void settle(bool final);

  std::filesystem::path output_dir_;
  std::string scenario_;
  std::int64_t start_ns_ = 0;
  std::optional<double> sp_heading_, sp_depth_;
  std::deque<Truth> truth_;      // the last samples, to interpolate
  std::deque<Pending> pending_;  // nav samples waiting for the truth after them
  std::vector<Row> rows_;
  bool any_truth_ = false;
  Reader<nav::NavState> nav_in_;
  Reader<control::Setpoint> setpoint_in_;
  Reader<sim::State> truth_in_;
  Reader<mission::MissionEvent> events_in_;
  struct Event {
    double t_s;
    int kind;
    std::string task_id, detail;
  };
  std::vector<Event> events_;
  void write_map(const std::vector<Row>& rows) const;
  Reader<control::BehaviorStatus> behaviors_in_;
  Reader<world::LocalMap> map_in_;
  std::optional<world::LocalMap> local_map_;
  std::shared_ptr<const world::HeightMap> world_;
  std::string map_png_ = "map.png";
  struct Waypoint {
    std::string label;
    double x_m, y_m;
  };
  std::vector<Waypoint> waypoints_;
  std::vector<std::string> behavior_rows_;  // behaviors.csv, formatted as they arrive
  // The faults figure: the newest fault list, and the supervisor's level at each change.
  void write_faults(const std::vector<Row>& rows) const;
  std::string faults_png_;
  std::int64_t epoch_ns_ = 0;  // the clock's start: fault times are scenario times from it
  Reader<system::FaultList> faults_in_;
  Reader<safety::SafetyStatus> safety_in_;
  std::optional<system::FaultList> faults_;
  struct Level {
    double t_s;
    int level;
  };
  std::vector<Level> levels_;
};

}  // namespace devre
