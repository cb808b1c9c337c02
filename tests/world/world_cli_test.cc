// The world from the command line: `devre world render` draws a world file (and reports a bad one
// in one line, exit 2), and `devre run scenarios/virtual_dock.yaml` leaves the mapper's local map.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <regex>

#include "devre/image/png.h"
#include "process.h"

namespace devre {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;
const fs::path kSource = DEVRE_SOURCE_DIR;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "devre-world-cli-test";
  fs::create_directories(dir);
  fs::remove(dir / name);
  return dir / name;
}

TEST(WorldCli, RenderWritesThePngAndSaysSo) {
  const fs::path out = scratch("dock.png");
  const auto r = test::run({DEVRE_EXECUTABLE, "world", "render", (kSource / "worlds/dock.yaml").string(),
                            "-o", out.string(), "--contour", "2", "--trajectory", "0,0;35,10;35,33"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat image = devre::image::read_png(out);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.channels(), 3);
  const std::string last = "wrote " + out.string() + " (" + std::to_string(image.cols) + " x " +
                           std::to_string(image.rows) + " px)\n";
  ASSERT_GE(r.out.size(), last.size());
  EXPECT_EQ(r.out.substr(r.out.size() - last.size()), last) << r.out;
  EXPECT_NE(r.out.find("world dock: 800 x 1000 cells"), std::string::npos) << r.out;
}

TEST(WorldCli, ProfileIsDrawnBelowTheMap) {
  const fs::path map_only = scratch("map.png"), with_profile = scratch("profile.png");
  const std::string world = (kSource / "worlds/dock.yaml").string();
  ASSERT_EQ(test::run({DEVRE_EXECUTABLE, "world", "render", world, "-o", map_only.string()}).exit_code, 0);
  const auto r = test::run({DEVRE_EXECUTABLE, "world", "render", world, "-o", with_profile.string(),
                            "--profile", "35,-10,35,50", "--trajectory", "35,10,3;35,33,3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const cv::Mat a = devre::image::read_png(map_only), b = devre::image::read_png(with_profile);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_GT(b.rows, a.rows + 300);
}

TEST(WorldCli, BadWorldFileIsOneLineAndExitTwo) {
  const auto r = test::run({DEVRE_EXECUTABLE, "world", "render",
                            (kSource / "tests/data/worlds/bad_resolution.yaml").string(), "-o",
                            scratch("bad.png").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_match(r.err, m, std::regex(R"(^(\S+):(\d+):(\d+): (\S+): .+\n$)"))) << r.err;
  EXPECT_EQ(fs::path(m[1].str()).filename(), "bad_resolution.yaml");
  EXPECT_EQ(m[2].str(), "4");
  EXPECT_EQ(m[4].str(), "resolution_m");
  EXPECT_FALSE(fs::exists(scratch("bad.png")));
  // A missing world file is a configuration error too.
  const auto missing = test::run({DEVRE_EXECUTABLE, "world", "render", "no_such_world.yaml"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(std::count(missing.err.begin(), missing.err.end(), '\n'), 1) << missing.err;
}

TEST(WorldCli, UsageErrorsAndHelp) {
  const std::string world = (kSource / "worlds/dock.yaml").string();
  const auto help = test::run({DEVRE_EXECUTABLE, "world", "render", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("--profile"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("--trajectory"), std::string::npos) << help.out;
  const auto profile = test::run({DEVRE_EXECUTABLE, "world", "render", world, "--profile", "1,2,3"});
  EXPECT_EQ(profile.exit_code, 2);
  EXPECT_NE(profile.err.find("--profile"), std::string::npos) << profile.err;
  const auto trajectory = test::run({DEVRE_EXECUTABLE, "world", "render", world, "--trajectory", "0,0;x,1"});
  EXPECT_EQ(trajectory.exit_code, 2);
  EXPECT_NE(trajectory.err.find("'x,1'"), std::string::npos) << trajectory.err;
  EXPECT_EQ(test::run({DEVRE_EXECUTABLE, "world"}).exit_code, 2);  // no subcommand
  // The world's own image is never overwritten.
  const auto own =
      test::run({DEVRE_EXECUTABLE, "world", "render", world, "-o", (kSource / "worlds/dock.png").string()});
  EXPECT_EQ(own.exit_code, 2);
}

TEST(WorldCli, VirtualDockRunLeavesTheLocalMap) {
  const fs::path out = fs::current_path() / "out/virtual_dock/local_map.png";
  fs::remove(out);
  const auto r = test::run({DEVRE_EXECUTABLE, "run", (kSource / "scenarios/virtual_dock.yaml").string(),
                            "--domain", test::domain(), "--clock", "lockstep"},
                           60s);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("mapper: "), std::string::npos) << r.err;
  const cv::Mat image = devre::image::read_png(out);
  ASSERT_FALSE(image.empty()) << out;
  EXPECT_GE(std::max(image.cols, image.rows), 800);
  // The mission: three horizontal transducers at 10 Hz for the 40 s below 0.5 m (the mapper
  // ignores readings near the surface) at least.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, std::regex(R"(mapper: (\d+) sonar beams, (\d+) cells known)")))
      << r.err;
  EXPECT_GT(std::stoi(m[1].str()), 3 * 10 * 40);
  EXPECT_GT(std::stoi(m[2].str()), 1000);
}

}  // namespace
}  // namespace devre
