#pragma once
// mapper: the local map of the paper's Fig. 7d, an occupancy grid in the horizontal plane built
// from the sonar readings placed at the navigation estimate (control code: it never reads the
// simulator's truth, so the map is the world as the vehicle senses it). The grid and its update are
// occupancy_grid.h.
//
//   reads   sensors/sonar, nav/state
//   writes  map/local (world::LocalMap, occupancy 0..100, 255 unknown) at publish_rate_hz;
//           output_dir/local_map.png (free white, occupied black, unknown grey, track in red)
//           every png_period_s and at shutdown; output_dir/local_map.csv at shutdown (x_m, y_m,
//           occupancy of every known cell's centre)
//   params  rate_hz          loop rate [Hz], default 10
//           publish_rate_hz  map/local rate [Hz], default 1
//           resolution_m     cell size [m], default 0.25
//           size_m           [x, y] extent [m], default [100, 100]
//           centre_m         [x, y] centre in {E} [m], default: the first navigation position
//           log_odds         {hit, miss, min, max, thickness_m, no_echo_is_free, free_confidence},
//                            defaults 0.85, -0.4, -2, 3.5, 1.5 cells, true, 0.5
//           min_depth_m      readings taken shallower than this navigation depth are ignored (a
//                            transducer at the surface sees the surface or nothing) [m], default 0.5
//           max_vertical     beams with |axis z| above this (down or up looking) are ignored,
//                            default 0.7; the others are projected onto the horizontal plane
//           max_pose_age_s   a reading whose stamp is further than this from every navigation
//                            sample is dropped [s], default 0.5
//           output_dir       default out/<scenario name>, relative to the working directory
//           png_period_s     [s], default 10; 0: only at shutdown
//           title            of the picture
//           echo_gate        {jump_m, window, confirm, max_gap_s}: an echo more than jump_m beyond
//                            the median of the transducer's last `window` echoes is held back as a
//                            multipath glitch (sensors/echo_gate.h), defaults 0.5, 5, 3, 1
// Each reading is placed at the navigation sample nearest to its stamp (heading only: roll and
// pitch are taken as 0). A reading that is not finite or has an impossible cone, or that the echo
// gate takes for a glitch, is rejected and counted.

#include <deque>
#include <filesystem>
#include <map>
#include <optional>

#include "devre/runtime/node.h"
#include "world/occupancy_grid.h"
#include "sensors/echo_gate.h"

namespace devre {

class MapperComponent final : public Component {
  DEVRE_NODE_HOOKS;
  void shutdown() override;

  // Writes local_map.png into output_dir; returns its path (nullopt before the grid exists).
  std::optional<std::filesystem::path> write_png() const;
  void write_csv() const;
  const std::optional<world::OccupancyGrid>& grid() const { return grid_; }

 private:
  struct NavPose {
    std::int64_t stamp_ns;
    Eigen::Vector2d position_E_m;
    double depth_m;
    double heading_rad;
  };
  const NavPose* pose_at(std::int64_t stamp_ns) const;
  void publish(Context& ctx);

  double publish_rate_hz_ = 1.0;
  double resolution_m_ = 0.25;
  Eigen::Vector2d size_m_{100.0, 100.0};
  std::optional<Eigen::Vector2d> centre_m_;
  world::LogOddsParams log_odds_;
  double max_vertical_ = 0.7;
  double min_depth_m_ = 0.5;
  std::int64_t max_pose_age_ns_ = 500'000'000;
  std::filesystem::path output_dir_;
  double png_period_s_ = 10.0;
  std::string title_;

  std::optional<world::OccupancyGrid> grid_;
  std::deque<NavPose> poses_;
  std::vector<Eigen::Vector2d> track_;
  std::uint64_t unplaced_ = 0;
  sensors::EchoGateParams echo_gate_;                // echo_gate: {...}
  std::map<std::uint32_t, sensors::EchoGate> gates_;  // per transducer, cleared at activation
  Reader<sensors::SonarRange> sonar_in_;
  Reader<nav::NavState> nav_in_;
  Writer<world::LocalMap> map_out_;
  std::int64_t next_publish_ns_ = 0, next_png_ns_ = 0;
};

}  // namespace devre
