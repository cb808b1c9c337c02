#pragma once
// fleet_log: the record of a fleet (the scenario's `vehicles:`), one picture of all of it.
//
//   reads   each vehicle's sim/state (its true track), nav/state (its navigated track),
//           map/local (its local map) and sim/contact; comms/acoustic_rx (the surface station's
//           modem: the vehicles' position reports, comms/position_report.h)
//   writes  at the end, in output_dir: truth.csv (t_s, vehicle, x_m, y_m, z_m: every sim/state
//           sample), fixes.csv (t_s, vehicle, x_m, y_m, depth_m, range_m: every acoustic fix the
//           surface received), and the figure (png, default fleet.png): the world's contours,
//           each vehicle's true and navigated track and its local map in its colour, the
//           acoustic fixes as crosses
//   params  rate_hz     [Hz], default 10
//           output_dir  default out/<scenario>
//           png         the figure's file name, default fleet.png
// It belongs to no vehicle: it reads each one's topics by name (topics::of_vehicle).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "devre/runtime/node.h"
#include "world/height_map.h"

namespace devre {

class FleetLogComponent final : public Component {
  DEVRE_NODE_HOOKS;
  void shutdown() override;

 private:
  struct Point {
    double t_s, x_m, y_m, z_m;
  };
  struct Vehicle {
    std::string name;
    std::vector<Point> truth, nav;
    std::optional<world::LocalMap> map;
    std::uint64_t contacts = 0;
    Reader<sim::State> truth_in;
    Reader<nav::NavState> nav_in;
    Reader<world::LocalMap> map_in;
    Reader<sim::Contact> contact_in;
  };
  struct Fix {
    double t_s;
    std::string vehicle;
    double x_m, y_m, depth_m, range_m;
  };
  void write_png() const;

  std::string scenario_;
  std::filesystem::path output_dir_;
  std::string png_;
  std::shared_ptr<const world::HeightMap> world_;
  std::vector<Vehicle> vehicles_;
  std::vector<Fix> fixes_;
  Reader<comms::AcousticReception> rx_in_;
  std::int64_t start_ns_ = 0;
  bool active_ = false;
};

}  // namespace devre
