// The shipped worlds: they load, they are what devre_make_worlds draws, and the dock world fits
// the paper's experiment 2 (the trajectory runs in water past the pier and a lateral sonar sees it).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "devre/image/png.h"
#include "devre/units.h"
#include "world/ray_tracer.h"
#include "world/sonar.h"
#include "world/world_file.h"

namespace devre::world {
namespace {

namespace fs = std::filesystem;

const fs::path kWorlds = fs::path(DEVRE_SOURCE_DIR) / "worlds";

TEST(ShippedWorlds, DockLoadsAsSixteenBit) {
  const World world = load_world(kWorlds / "dock.yaml");
  EXPECT_EQ(world.name, "dock");
  EXPECT_EQ(devre::image::read_png(world.image_path).depth(), CV_16U);
  EXPECT_DOUBLE_EQ(world.map.x_min_m(), -20.0);
  EXPECT_DOUBLE_EQ(world.map.x_max_m(), 80.0);
  EXPECT_DOUBLE_EQ(world.map.y_min_m(), -20.0);
  EXPECT_DOUBLE_EQ(world.map.y_max_m(), 60.0);
  EXPECT_NEAR(*world.map.depth_at(0.0, 0.0), 9.0, 0.6);
}

TEST(ShippedWorlds, DockPierStandsWhereThePaperNeedsIt) {
  const World world = load_world(kWorlds / "dock.yaml");
  const HeightMap& map = world.map;
  // Inside the pier: dry. Just outside its walls: the basin, about 9 m.
  for (const Vec2& p : {Vec2(39.05, 12.05), Vec2(43.95, 30.95), Vec2(41.5, 21.5)}) {
    EXPECT_LE(*map.depth_at(p.x(), p.y()), 0.0) << p.transpose();
  }
  for (const Vec2& p : {Vec2(38.9, 20.0), Vec2(44.1, 20.0), Vec2(41.5, 11.9), Vec2(41.5, 31.1)}) {
    EXPECT_GT(*map.depth_at(p.x(), p.y()), 8.0) << p.transpose();
  }
  // The whole trajectory (0,0,0) -> (35,10,0) -> (35,10,3) -> (35,33,3) -> (35,33,0) is in water at
  // least 4 m above the bottom and 3.5 m from anything dry.
  const Vec2 legs[][2] = {{Vec2(0, 0), Vec2(35, 10)}, {Vec2(35, 10), Vec2(35, 33)}};
  for (const auto& leg : legs) {
    for (double f = 0.0; f <= 1.0; f += 0.001) {
      const Vec2 p = leg[0] + f * (leg[1] - leg[0]);
      EXPECT_GT(*map.depth_at(p.x(), p.y()), 7.0) << p.transpose();
      for (double a = 0.0; a < 2.0 * kPi; a += kPi / 16) {
        const Vec2 q = p + 3.5 * Vec2(std::cos(a), std::sin(a));
        EXPECT_GT(*map.depth_at(q.x(), q.y()), 0.0) << q.transpose();
      }
    }
  }
}

TEST(ShippedWorlds, PortSonarSeesThePierAlongTheLeg) {
  const World world = load_world(kWorlds / "dock.yaml");
  const GridTracer tracer(world.map);
  Transducer port;
  port.axis_G = -Eigen::Vector3d::UnitY();  // heading east, port looks north
  port.aperture_deg = 10.0;
  port.max_range_m = 20.0;
  const SonarBeam beam(port, ConeSampling{3, 8});
  Pose pose;
  pose.theta_rad = Eigen::Vector3d(0.0, 0.0, kPi / 2);  // heading east along the leg
  for (double y = 14.0; y <= 29.0; y += 1.0) {
    pose.r_E_m = Eigen::Vector3d(35.0, y, 3.0);
    const SonarReading r = beam.measure(tracer, pose);
    ASSERT_EQ(r.status, EchoStatus::kEcho) << "y = " << y;
    EXPECT_NEAR(r.range_m, 4.0, 0.01) << "y = " << y;
  }
  // Past the pier's east end the beam looks over open water to the piles and the shore beyond.
  pose.r_E_m = Eigen::Vector3d(35.0, 40.0, 3.0);
  const SonarReading beyond = beam.measure(tracer, pose);
  EXPECT_TRUE(beyond.status == EchoStatus::kNoEcho || beyond.range_m > 10.0);
}

TEST(ShippedWorlds, LakeLoadsAsEightBit) {
  const World world = load_world(kWorlds / "lake.yaml");
  EXPECT_EQ(world.name, "lake");
  EXPECT_EQ(devre::image::read_png(world.image_path).depth(), CV_8U);
  EXPECT_DOUBLE_EQ(world.map.x_max_m() - world.map.x_min_m(), 300.0);
  EXPECT_DOUBLE_EQ(world.map.y_max_m() - world.map.y_min_m(), 300.0);
  EXPECT_GT(*world.map.depth_at(0.0, 0.0), 10.0);
  EXPECT_GT(world.map.max_depth_m(), 15.0f);
  EXPECT_LT(world.map.max_depth_m(), 20.0f);
  EXPECT_LT(world.map.min_depth_m(), 0.0f);  // it has shores
}

TEST(ShippedWorlds, PngsAreWhatTheGeneratorDraws) {
  const fs::path out =
      fs::temp_directory_path() / ("devre_make_worlds_" + std::to_string(std::random_device{}()));
  const std::string command = std::string(DEVRE_MAKE_WORLDS) + " " + out.string() + " > /dev/null";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
  for (const char* name : {"lake.png", "dock.png"}) {
    const cv::Mat shipped = devre::image::read_png(kWorlds / name);
    const cv::Mat drawn = devre::image::read_png(out / name);
    ASSERT_FALSE(shipped.empty()) << name;
    ASSERT_FALSE(drawn.empty()) << name;
    ASSERT_EQ(shipped.type(), drawn.type()) << name;
    ASSERT_EQ(shipped.size(), drawn.size()) << name;
    // Pixels, not bytes: another zlib may compress the same pixels differently.
    EXPECT_EQ(cv::norm(shipped, drawn, cv::NORM_INF), 0.0)
        << name << " differs: rerun devre_make_worlds worlds";
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace devre::world
