// The sonar and the mapper as DDS participants in the dock world. The test plays the dynamics
// (a constant sim/state) and navigation (a constant nav/state):
//  - virtual mode: the port transducer, beside the pier, reads the geometric distance to its wall
//    (the world core's ideal reading) plus Table 1 noise, every transducer at its index, marked
//    VIRTUAL with the instance name and stamped with the pose it was measured from; the mapper
//    publishes a map/local with the wall occupied and the water in front free;
//  - hybrid mode: the readings follow the navigation pose, not the truth.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "eventually.h"
#include "lockstep_run.h"
#include "scenario_host.h"
#include "sonar_component.h"
#include "world/ray_tracer.h"
#include "world/sonar.h"
#include "world/world_file.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
const std::filesystem::path kSource = DEVRE_SOURCE_DIR;

struct TestPose {
  double x_m, y_m, depth_m, heading_deg;
};

// The probe's side of a lockstep run: from step `from_k` on, a constant sim/state at 50 Hz or,
// when a navigation pose is given too, the truth at even steps and nav/state at odd ones (25 Hz
// each, so that a reading's stamp tells which pose it was measured from); every sonar reading and the newest map it receives, and the
// stamps of the truth samples it wrote.
struct PoseProbe {
  void attach(test::LockstepRun& run, TestPose truth, std::optional<TestPose> nav, std::uint64_t from_k = 0) {
    run.probe(
        50.0,
        [this](Context& ctx) {
          truth_out = ctx.bus().writer(topics::kSimState, {common::SOURCE_VIRTUAL, "dynamics"});
          nav_out = ctx.bus().writer(topics::kNavState, {common::SOURCE_REAL, "navigation"});
          sonar_in = ctx.bus().reader(topics::kSonar, 4096);
          maps_in = ctx.bus().reader(topics::kLocalMap, 16);
        },
        [this, truth, nav, from_k](Context& ctx, std::uint64_t k) {
          for (auto& r : sonar_in.take()) sonar.emplace_back(ctx.now_ns(), std::move(r));
          if (auto m = test::last_of(maps_in)) map = std::move(m);
          if (before) before(ctx, k);
          if (k < from_k) return;
          if (nav && k % 2 == 1) {
            nav::NavState n;
            n.x_m(nav->x_m);
            n.y_m(nav->y_m);
            n.depth_m(nav->depth_m);
            n.heading_deg(nav->heading_deg);
            nav_out.write(n);
            return;
          }
          sim::State s;
          s.position_E_m().x(truth.x_m);
          s.position_E_m().y(truth.y_m);
          s.position_E_m().z(truth.depth_m);
          s.orientation().yaw_rad(deg_to_rad(truth.heading_deg));
          truth_out.write(s);
          truth_stamps.insert(s.header().stamp_ns());
        });
  }
  bool published_truth_at(std::int64_t stamp_ns) const { return truth_stamps.count(stamp_ns) != 0; }
  // The readings received at or after scenario time t_s.
  std::vector<sensors::SonarRange> sonar_from(double t_s) const {
    std::vector<sensors::SonarRange> out;
    for (const auto& [at_ns, r] : sonar) {
      if (at_ns >= s_to_ns(t_s)) out.push_back(r);
    }
    return out;
  }

  std::function<void(Context&, std::uint64_t)> before;  // the test's own work at each step
  Writer<sim::State> truth_out;
  Writer<nav::NavState> nav_out;
  Reader<sensors::SonarRange> sonar_in;
  Reader<world::LocalMap> maps_in;
  std::vector<std::pair<std::int64_t, sensors::SonarRange>> sonar;  // (received at, reading)
  std::optional<world::LocalMap> map;
  std::set<std::int64_t> truth_stamps;
};

// GARBI's transducer `index` from the vehicle file, with the sonar's default cone sampling.
world::SonarBeam garbi_beam(std::size_t index) {
  const ConfigNode vehicle = ConfigNode::load_file(kSource / "scenarios/vehicles/garbi.yaml");
  const auto items = vehicle.child("sonar").child("transducers").items();
  return world::SonarBeam(world::Transducer::from_config(items.at(index)), world::ConeSampling{});
}

// The noise-free reading of GARBI's transducer `index` at `pose` in the dock world.
world::SonarReading ideal(std::size_t index, const TestPose& p) {
  static const world::World dock = world::load_world(kSource / "worlds/dock.yaml");
  static const world::GridTracer tracer(dock.map);
  world::Pose pose;
  pose.r_E_m = Eigen::Vector3d(p.x_m, p.y_m, p.depth_m);
  pose.theta_rad = Eigen::Vector3d(0.0, 0.0, deg_to_rad(p.heading_deg));
  return garbi_beam(index).measure(tracer, pose);
}

std::map<unsigned, std::vector<sensors::SonarRange>> by_transducer(std::vector<sensors::SonarRange> samples) {
  std::map<unsigned, std::vector<sensors::SonarRange>> out;
  for (auto& s : samples) out[s.transducer()].push_back(std::move(s));
  return out;
}

// Mean and sample standard deviation of the echo ranges.
std::pair<double, double> mean_sd(const std::vector<sensors::SonarRange>& list) {
  double sum = 0.0, sum2 = 0.0;
  for (const auto& s : list) sum += s.range_m();
  const double mean = sum / static_cast<double>(list.size());
  for (const auto& s : list) sum2 += (s.range_m() - mean) * (s.range_m() - mean);
  return {mean, std::sqrt(sum2 / static_cast<double>(list.size() - 1))};
}

// The readings of one transducer match `expected` within what N samples of N(0, sigma^2) allow:
// the mean within 4.5 standard errors, the standard deviation within 4.5 of its own standard
// errors (sigma / sqrt(2 (N - 1))).
void expect_matches(const std::vector<sensors::SonarRange>& list, const world::SonarReading& expected,
                    double sigma_m) {
  ASSERT_EQ(expected.status, world::EchoStatus::kEcho);
  ASSERT_GE(list.size(), 20u);
  for (const auto& s : list) ASSERT_EQ(s.status(), sensors::RANGE_ECHO);
  const double n = static_cast<double>(list.size());
  const auto [mean, sd] = mean_sd(list);
  EXPECT_NEAR(mean, expected.range_m, 4.5 * sigma_m / std::sqrt(n)) << "n = " << n;
  EXPECT_NEAR(sd, sigma_m, 4.5 * sigma_m / std::sqrt(2.0 * (n - 1.0))) << "n = " << n;
}

// Beside the pier (x 39..44, y 12..31), heading east at 3 m: the port transducer looks at its wall.
constexpr TestPose kBesidePier{35.0, 20.0, 3.0, 90.0};

constexpr const char* kVirtual = "tests/data/scenarios/sonar_virtual.yaml";

TEST(SonarVirtualTest, PortReadsTheDistanceToThePierWithTableOneNoise) {
  test::LockstepRun run(kVirtual);
  PoseProbe poses;
  poses.attach(run, kBesidePier, kBesidePier);
  ASSERT_TRUE(run.run(4.0));  // 80 readings of each transducer at 20 Hz
  const auto got = by_transducer(poses.sonar_from(0.0));

  // Every transducer of the vehicle file, by index, marked VIRTUAL with the instance's name,
  // carrying its cone, stamped with a pose sample's stamp.
  ASSERT_EQ(got.size(), 4u);
  for (const auto& [index, list] : got) {
    ASSERT_LT(index, 4u);
    ASSERT_FALSE(list.empty());
    const world::Transducer t = garbi_beam(index).transducer();
    for (const auto& s : list) {
      EXPECT_EQ(s.header().source(), common::SOURCE_VIRTUAL);
      EXPECT_EQ(s.header().source_id(), "sonar");
      EXPECT_TRUE(poses.published_truth_at(s.header().stamp_ns())) << "index " << index;
      EXPECT_DOUBLE_EQ(s.aperture_deg(), t.aperture_deg);
      EXPECT_DOUBLE_EQ(s.min_range_m(), t.min_range_m);
      EXPECT_DOUBLE_EQ(s.max_range_m(), t.max_range_m);
      EXPECT_DOUBLE_EQ(s.mount_G_m().y(), t.mount_G_m.y());
      EXPECT_DOUBLE_EQ(s.axis_G().y(), t.axis_G.y());
    }
  }
  EXPECT_GT(got.at(1).size(), 50u);

  // Port (index 1): the pier's south wall, x = 39, from the transducer 0.35 m to port of 35.
  const world::SonarReading port = ideal(1, kBesidePier);
  EXPECT_NEAR(port.range_m, 39.0 - 35.35, 0.05);
  expect_matches(got.at(1), port, 0.057);
  // Down (index 3): the basin's floor, about 9 m, from 0.45 m below the centre at 3 m.
  const world::SonarReading down = ideal(3, kBesidePier);
  EXPECT_NEAR(down.range_m, 5.5, 0.6);
  expect_matches(got.at(3), down, 0.057);
  // Starboard (index 2) looks south over 50 m of water: no echo within 30 m.
  ASSERT_EQ(ideal(2, kBesidePier).status, world::EchoStatus::kNoEcho);
  for (const auto& s : got.at(2)) EXPECT_EQ(s.status(), sensors::RANGE_NO_ECHO);

  // The mapper: the pier's wall occupied, the water between it and the vehicle free.
  const auto& map = poses.map;
  ASSERT_TRUE(map.has_value());
  EXPECT_EQ(map->size_x(), 400u);
  EXPECT_EQ(map->size_y(), 400u);
  EXPECT_DOUBLE_EQ(map->resolution_m(), 0.25);
  EXPECT_DOUBLE_EQ(map->origin_x_m(), 35.0 - 50.0);  // centred on the first navigation position
  EXPECT_DOUBLE_EQ(map->origin_y_m(), 20.0 - 50.0);
  ASSERT_EQ(map->occupancy().size(), 400u * 400u);
  auto cell = [&](double x, double y) {
    const auto i = static_cast<std::size_t>((x - map->origin_x_m()) / map->resolution_m());
    const auto j = static_cast<std::size_t>((y - map->origin_y_m()) / map->resolution_m());
    return static_cast<int>(map->occupancy()[i * map->size_y() + j]);
  };
  EXPECT_GT(cell(39.1, 20.0), 50);
  EXPECT_LT(cell(37.0, 20.0), 50);
  EXPECT_EQ(cell(42.0, 20.0), 255);  // inside the pier: never seen
  EXPECT_LT(cell(10.0, 20.0), 50);   // south: the starboard beam's 30 m without echo are free
  EXPECT_EQ(cell(2.0, 20.0), 255);   // beyond them: unknown
}

// 0-0.4 s: 20 poses that are not finite; 0.4-0.7 s: silence (six sonar periods); from 0.7 s a
// good pose at 50 Hz.
TEST(SonarVirtualTest, NonFinitePosesAreRejectedAndDoNotStopTheSonar) {
  test::LockstepRun run(kVirtual);
  PoseProbe poses;
  poses.before = [&](Context&, std::uint64_t k) {
    if (k >= 20) return;
    sim::State s;
    s.position_E_m().x(std::nan(""));
    poses.truth_out.write(s);
  };
  poses.attach(run, kBesidePier, std::nullopt, 35);
  ASSERT_TRUE(run.run(2.0));
  std::size_t before_good = 0;
  for (const auto& [at_ns, r] : poses.sonar) before_good += at_ns <= s_to_ns(0.7) ? 1 : 0;
  EXPECT_EQ(before_good, 0u) << "published from a non-finite pose";
  const auto after = by_transducer(poses.sonar_from(0.7));
  EXPECT_GT(after.count(1) != 0 ? after.at(1).size() : 0u, 10u) << "the sonar stopped after bad input";
  EXPECT_EQ(run.health("sonar").rejected(), 20u) << run.health("sonar").last_reject();
}

TEST(SonarHybridTest, ReadingsFollowTheNavigationPoseNotTheTruth) {
  // The navigation estimate puts the vehicle 2 m closer to the pier than the truth does.
  const TestPose nav{37.0, 20.0, 3.0, 90.0};
  test::LockstepRun run("tests/data/scenarios/sonar_hybrid.yaml");
  PoseProbe poses;
  poses.attach(run, kBesidePier, nav);
  ASSERT_TRUE(run.run(3.0));
  const auto got = by_transducer(poses.sonar_from(0.0));
  ASSERT_EQ(got.count(1), 1u);
  const world::SonarReading from_nav = ideal(1, nav);
  const world::SonarReading from_truth = ideal(1, kBesidePier);
  EXPECT_NEAR(from_nav.range_m, 39.0 - 37.35, 0.05);
  expect_matches(got.at(1), from_nav, 0.057);
  EXPECT_GT(mean_sd(got.at(1)).first, 0.0);
  EXPECT_GT(from_truth.range_m - mean_sd(got.at(1)).first, 1.8);
  for (const auto& s : got.at(1)) EXPECT_FALSE(poses.published_truth_at(s.header().stamp_ns()));
}

TEST(SonarConfig, PoseSourceDefaultsByModeAndCanBeChosen) {
  auto pose_from = [](const std::string& scenario_text) {
    const auto dir = std::filesystem::temp_directory_path() / "devre-sonar-config";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "s.yaml") << scenario_text;
    auto s = Scenario::load(dir / "s.yaml", builtin_registry());
    auto instances = instantiate(*s, builtin_registry(), {"sonar"});
    auto* sonar = dynamic_cast<SonarComponent*>(instances.at(0).second.get());
    EXPECT_NE(sonar, nullptr);
    EXPECT_EQ(sonar->beams().size(), 4u);
    EXPECT_EQ(sonar->transducer_names(), (std::vector<std::string>{"forward", "port", "starboard", "down"}));
    return sonar->pose_from();
  };
  const std::string head = "name: s\nworld: " + (kSource / "worlds/dock.yaml").string() +
                           "\nvehicle: " + (kSource / "scenarios/vehicles/garbi.yaml").string() + "\n";
  using P = SonarComponent::PoseFrom;
  EXPECT_EQ(pose_from(head + "mode: virtual\nsensors:\n  sonar: {}\n"), P::kTruth);
  EXPECT_EQ(pose_from(head + "mode: hybrid\nsensors:\n  sonar: {source: virtual}\n"), P::kNavigation);
  EXPECT_EQ(pose_from(head + "mode: hybrid\nsensors:\n  sonar: {source: virtual, pose_from: truth}\n"),
            P::kTruth);
  EXPECT_EQ(pose_from(head + "mode: virtual\nsensors:\n  sonar: {pose_from: navigation}\n"), P::kNavigation);
}

}  // namespace
}  // namespace devre
