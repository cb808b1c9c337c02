// The sonar and the mapper as DDS participants in the dock world. The test plays the dynamics
// (a constant sim/state) and navigation (a constant nav/state):
//  - virtual mode: the port transducer, beside the pier, reads the geometric distance to its wall
//    (the world core's ideal reading) plus Table 1 noise, every transducer at its index, marked
//    VIRTUAL with the instance name and stamped with the pose it was measured from; the mapper
//    publishes a map/local with the wall occupied and the water in front free;
//  - hybrid mode: the readings follow the navigation pose, not the truth.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "eventually.h"
#include "scenario_host.h"
#include "sonar_component.h"
#include "world/ray_tracer.h"
#include "world/sonar.h"
#include "world/world_file.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
constexpr double kPi = 3.14159265358979323846;
const std::filesystem::path kSource = DEVRE_SOURCE_DIR;

struct TestPose {
  double x_m, y_m, depth_m, heading_deg;
};

// Publishes a constant sim/state and, if asked, a constant nav/state at 50 Hz; remembers the
// stamps of the truth samples it wrote.
class PosePublisher {
 public:
  PosePublisher(TestPose truth, std::optional<TestPose> nav)
      : bus_(std::stoi(test::domain()), "test-poses"),
        truth_out_(bus_.writer(topics::kSimState, {common::SOURCE_VIRTUAL, "dynamics"})),
        nav_out_(bus_.writer(topics::kNavState, {common::SOURCE_REAL, "navigation"})) {
    thread_ = std::thread([this, truth, nav] {
      while (!stop_) {
        sim::State s;
        s.position_E_m().x(truth.x_m);
        s.position_E_m().y(truth.y_m);
        s.position_E_m().z(truth.depth_m);
        s.orientation().yaw_rad(truth.heading_deg * kPi / 180.0);
        truth_out_.write(s);
        {
          std::lock_guard<std::mutex> lock(mutex_);
          truth_stamps_.insert(s.header().stamp_ns());
        }
        if (nav) {
          nav::NavState n;
          n.x_m(nav->x_m);
          n.y_m(nav->y_m);
          n.depth_m(nav->depth_m);
          n.heading_deg(nav->heading_deg);
          nav_out_.write(n);
        }
        std::this_thread::sleep_for(20ms);
      }
    });
  }
  ~PosePublisher() {
    stop_ = true;
    thread_.join();
  }
  bool published_truth_at(std::int64_t stamp_ns) const {
    std::lock_guard<std::mutex> lock(mutex_);
    return truth_stamps_.count(stamp_ns) != 0;
  }

 private:
  Participant bus_;
  Writer<sim::State> truth_out_;
  Writer<nav::NavState> nav_out_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;
  std::set<std::int64_t> truth_stamps_;
  std::thread thread_;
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
  pose.theta_rad = Eigen::Vector3d(0.0, 0.0, p.heading_deg * kPi / 180.0);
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

class SonarVirtualTest : public test::ScenarioHostTest {
 protected:
  SonarVirtualTest() : ScenarioHostTest("tests/data/scenarios/sonar_virtual.yaml") {}
};

TEST_F(SonarVirtualTest, PortReadsTheDistanceToThePierWithTableOneNoise) {
  PosePublisher poses(kBesidePier, kBesidePier);
  Participant probe(domain_id(), "probe");
  auto sonar = probe.reader(topics::kSonar, 4096);
  auto maps = probe.reader(topics::kLocalMap, 16);
  // Discovery: the first readings; then at least 50 of the port transducer's (20 Hz, ~2.5 s).
  ASSERT_TRUE(test::eventually([&] { return !sonar.take().empty(); }, 10s));
  const auto got = by_transducer(test::collect(sonar, [](const auto& all) {
    const auto b = by_transducer(all);
    return b.size() == 4 && b.count(1) && b.at(1).size() > 50;
  }));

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
  std::optional<world::LocalMap> map;
  ASSERT_TRUE(test::eventually([&] {
    if (auto m = test::last_of(maps)) map = std::move(m);
    return map.has_value();
  }));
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

TEST_F(SonarVirtualTest, NonFinitePosesAreRejectedAndDoNotStopTheSonar) {
  Participant probe(domain_id(), "probe-bad");
  auto sonar = probe.reader(topics::kSonar, 4096);
  auto health = probe.reader(topics::kHealth, 1024);
  auto truth = probe.writer(topics::kSimState, {common::SOURCE_VIRTUAL, "dynamics"});
  ASSERT_TRUE(test::eventually([&] { return truth.matched() > 0 && sonar.matched() > 0; }, 10s));
  for (int k = 0; k < 20; ++k) {
    sim::State s;
    s.position_E_m().x(std::nan(""));
    truth.write(s);
    std::this_thread::sleep_for(20ms);
  }
  std::this_thread::sleep_for(300ms);  // the observation window: six sonar periods of silence
  EXPECT_TRUE(sonar.take().empty()) << "published from a non-finite pose";
  std::map<unsigned, std::vector<sensors::SonarRange>> after;
  {
    PosePublisher poses(kBesidePier, std::nullopt);
    after = by_transducer(test::collect(sonar, [](const auto& all) {
      const auto b = by_transducer(all);
      return b.count(1) && b.at(1).size() > 10;
    }));
  }
  EXPECT_GT(after.count(1) != 0 ? after.at(1).size() : 0u, 10u) << "the sonar stopped after bad input";
  std::uint64_t rejected = 0;
  for (const auto& h : health.take()) {
    if (h.header().source_id() == "sonar") rejected = std::max<std::uint64_t>(rejected, h.rejected());
  }
  EXPECT_GE(rejected, 15u);
}

class SonarHybridTest : public test::ScenarioHostTest {
 protected:
  SonarHybridTest() : ScenarioHostTest("tests/data/scenarios/sonar_hybrid.yaml") {}
};

TEST_F(SonarHybridTest, ReadingsFollowTheNavigationPoseNotTheTruth) {
  // The navigation estimate puts the vehicle 2 m closer to the pier than the truth does.
  const TestPose nav{37.0, 20.0, 3.0, 90.0};
  PosePublisher poses(kBesidePier, nav);
  Participant probe(domain_id(), "probe-hybrid");
  auto sonar = probe.reader(topics::kSonar, 4096);
  ASSERT_TRUE(test::eventually([&] { return !sonar.take().empty(); }, 10s));
  const auto got = by_transducer(test::collect(sonar, [](const auto& all) {
    const auto b = by_transducer(all);
    return b.count(1) && b.at(1).size() > 40;
  }));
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
