#pragma once
// sonar: the virtual sonar of the world service (paper sections 3.2.2 and 4): each transducer is a
// cone cast against the scenario's world (the graphical method), and its reading is the axial
// distance of the nearest impact plus the Table 1 error.
//
//   reads   sim/state (pose_from: truth) or nav/state (pose_from: navigation), system/sources
//   writes  sensors/sonar: one SonarRange per transducer per period, stamped with the pose sample's
//           stamp, SOURCE_VIRTUAL, source_id = the instance name
//   params  rate_hz      readings per second of every transducer [Hz], default 10
//           pose_from    truth (sim/state: virtual mode) | navigation (nav/state: hybrid mode, the
//                        real vehicle's estimate senses the virtual world; x_m, y_m, depth_m,
//                        heading_deg, roll and pitch 0); default navigation when the scenario's
//                        mode is hybrid, else truth
//           transducers  list of {name, mount_G_m, axis_G, aperture_deg, min_range_m, max_range_m}
//                        (world/sonar.h); default: the vehicle file's sonar.transducers; the index
//                        in this list is SonarRange.transducer
//           cone         {rings, rays_per_ring}: the rays that sample each cone, default 3 x 8
//           noise        {mean_m, sigma_m, glitch_probability, glitch_period, glitch_mean_m,
//                        glitch_sigma_m} (world/sonar_noise.h), default Table 1: 0, 0.057 m
//           driver       a real sonar's driver, required for source: real (none is built yet)
// The world is the scenario's world: file (world_file.h). The sonar is a sensor: it is declared
// under sensors:, its source (virtual or off; real needs a driver) follows system/sources, and it
// publishes only while its source in force is virtual. Each transducer draws its noise from its
// own stream, derived from the scenario seed and the instance name. A pose that is not finite is
// rejected and counted. In a fleet the other vehicles' hulls (their vehicle files' envelope
// boxes, where their sim/state puts them) are in the world too: a cone sees them as it sees the
// terrain.

#include <memory>
#include <optional>
#include <vector>

#include "devre/runtime/node.h"
#include "other_vehicles.h"
#include "devre/runtime/sources.h"
#include "world/ray_tracer.h"
#include "world/sonar.h"
#include "world/sonar_noise.h"

namespace devre {

class SonarComponent final : public Component {
  DEVRE_NODE_HOOKS;
  enum class PoseFrom { kTruth, kNavigation };
  void shutdown() override;

  PoseFrom pose_from() const { return pose_from_; }
  const std::vector<world::SonarBeam>& beams() const { return beams_; }
  const std::vector<std::string>& transducer_names() const { return names_; }

 private:
  struct PoseSample {
    world::Pose pose;
    std::int64_t stamp_ns = 0;
  };
  void take_poses(Context& ctx);
  void publish(const PoseSample& pose);

  PoseFrom pose_from_ = PoseFrom::kTruth;
  std::vector<world::SonarBeam> beams_;
  std::vector<std::string> names_;
  world::SonarNoiseParams noise_params_;
  std::shared_ptr<const world::GridTracer> tracer_;
  OtherVehicles others_;
  std::uint64_t seed_ = 0;

  std::vector<world::SonarNoise> noise_;
  std::optional<SourceFollower> source_;
  std::optional<PoseSample> latest_;
  Reader<sim::State> truth_in_;
  Reader<nav::NavState> nav_in_;
  Reader<system::SourceSelection> sources_;
  Writer<sensors::SonarRange> out_;
  std::int64_t next_publish_ns_ = 0;
  std::int64_t period_ns_ = 0;
  std::int64_t activated_ns_ = 0;
  bool stale_reported_ = false;
};

}  // namespace devre
