// World files: a good file loads; every bad one is a ConfigError naming the YAML file, the line of
// the offending key and the key.

#include "devre/image/png.h"
#include "world/world_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace devre::world {
namespace {

namespace fs = std::filesystem;

class WorldFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("devre_world_file_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
         "_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
    // 40 x 30 px at 0.5 m: x in [-10, 10], y in [-5, 10]; (0, 0) is in water.
    cv::Mat gray(40, 30, CV_8UC1, cv::Scalar(64));
    devre::image::write_png(dir_ / "good.png", gray);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `yaml` as world.yaml and returns its path.
  fs::path write_yaml(const std::string& yaml) const {
    const fs::path p = dir_ / "world.yaml";
    std::ofstream(p) << yaml;
    return p;
  }
  static std::string yaml_with(const std::string& image, const std::string& resolution,
                               const std::string& extra = "", const std::string& origin = "[10.0, -5.0]") {
    return "name: test\n"
           "image: " +
           image +
           "\n"
           "resolution_m: " +
           resolution +
           "\n"
           "origin_m: " +
           origin +
           "\n"
           "depth_black_m: 20.0\n"
           "depth_white_m: -2.0\n" +
           extra;
  }
  // Line number (1-based) of the first line of `yaml` that starts with `key`.
  static int line_of(const std::string& yaml, const std::string& key) {
    int line = 1;
    std::size_t pos = 0;
    while (pos < yaml.size()) {
      if (yaml.compare(pos, key.size(), key) == 0) return line;
      pos = yaml.find('\n', pos);
      if (pos == std::string::npos) break;
      ++pos;
      ++line;
    }
    return -1;
  }
  // Expects load_world to fail with FILE:LINE:COL: KEY: ... for the key at `key`'s line.
  void expect_error(const std::string& yaml, const std::string& key, const std::string& words) const {
    const fs::path p = write_yaml(yaml);
    try {
      load_world(p);
      FAIL() << "no error for " << key;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.file(), p.string()) << what;
      EXPECT_EQ(e.line(), line_of(yaml, key + ":")) << what;
      EXPECT_EQ(e.key(), key) << what;
      EXPECT_NE(what.find(p.string() + ":" + std::to_string(e.line()) + ":"), std::string::npos) << what;
      EXPECT_NE(what.find(words), std::string::npos) << what;
    }
  }

  fs::path dir_;
};

TEST_F(WorldFileTest, GoodFileLoads) {
  const World world = load_world(write_yaml(yaml_with("good.png", "0.5", "description: a test\n")));
  EXPECT_EQ(world.name, "test");
  EXPECT_EQ(world.description, "a test");
  EXPECT_EQ(world.map.rows(), 40);
  EXPECT_EQ(world.map.cols(), 30);
  EXPECT_DOUBLE_EQ(world.map.x_min_m(), -10.0);
  EXPECT_DOUBLE_EQ(world.map.y_max_m(), 10.0);
  EXPECT_EQ(world.start_E_m, Vec2::Zero());
  EXPECT_NEAR(*world.map.depth_at(0.0, 0.0), 20.0 - 22.0 * 64.0 / 255.0, 1e-5);
  EXPECT_EQ(world.image_path, dir_ / "good.png");
}

TEST_F(WorldFileTest, SixteenBitImagesLoad) {
  cv::Mat gray(10, 10, CV_16UC1, cv::Scalar(32768));
  devre::image::write_png(dir_ / "deep.png", gray);
  const World world = load_world(write_yaml(yaml_with("deep.png", "2.0")));
  EXPECT_NEAR(*world.map.depth_at(0.0, 0.0), 20.0 - 22.0 * 32768.0 / 65535.0, 1e-5);
}

TEST_F(WorldFileTest, StartDefaultsToTheOriginAndCanBeGiven) {
  const World world = load_world(write_yaml(yaml_with("good.png", "0.5", "start_m: [5.0, 7.5]\n")));
  EXPECT_EQ(world.start_E_m, Vec2(5.0, 7.5));
}

TEST_F(WorldFileTest, MissingImage) {
  expect_error(yaml_with("nothere.png", "0.5"), "image", "file not found");
}

TEST_F(WorldFileTest, CorruptImage) {
  std::ofstream(dir_ / "corrupt.png", std::ios::binary)
      << "\x89PNG\r\n\x1a\n this is not really a PNG at all";
  expect_error(yaml_with("corrupt.png", "0.5"), "image", "cannot decode");
  std::ofstream(dir_ / "garbage.png", std::ios::binary) << std::string(1000, '\x5a');
  expect_error(yaml_with("garbage.png", "0.5"), "image", "cannot decode");
}

TEST_F(WorldFileTest, ColourImage) {
  cv::Mat colour(20, 20, CV_8UC3, cv::Scalar(10, 200, 30));
  devre::image::write_png(dir_ / "colour.png", colour);
  expect_error(yaml_with("colour.png", "0.5"), "image", "colour image (3 channels)");
  cv::Mat rgba(20, 20, CV_8UC4, cv::Scalar(10, 200, 30, 255));
  devre::image::write_png(dir_ / "rgba.png", rgba);
  expect_error(yaml_with("rgba.png", "0.5"), "image", "colour image (4 channels)");
}

TEST_F(WorldFileTest, ZeroResolution) {
  expect_error(yaml_with("good.png", "0"), "resolution_m", "out of range");
}

TEST_F(WorldFileTest, NegativeResolution) {
  expect_error(yaml_with("good.png", "-0.5"), "resolution_m", "out of range");
}

TEST_F(WorldFileTest, StartOutsideTheMap) {
  expect_error(yaml_with("good.png", "0.5", "start_m: [50.0, 0.0]\n"), "start_m", "outside the map");
}

TEST_F(WorldFileTest, OriginThatLeavesTheStartOffTheMap) {
  // North-west corner at (100, 100): the map covers x in [80, 100], y in [100, 115], far from (0, 0).
  expect_error(yaml_with("good.png", "0.5", "", "[100.0, 100.0]"), "origin_m", "origin outside the map");
}

TEST_F(WorldFileTest, StartOnDryLand) {
  cv::Mat gray(40, 30, CV_8UC1, cv::Scalar(255));  // all white = -2 m, dry
  devre::image::write_png(dir_ / "dry.png", gray);
  expect_error(yaml_with("dry.png", "0.5"), "origin_m", "dry land");
}

TEST_F(WorldFileTest, UnknownKey) {
  expect_error(yaml_with("good.png", "0.5", "resolution: 0.5\n"), "resolution", "unknown key");
}

TEST_F(WorldFileTest, BlackEqualsWhite) {
  std::string yaml = yaml_with("good.png", "0.5");
  yaml.replace(yaml.find("depth_white_m: -2.0"), 19, "depth_white_m: 20.0");
  expect_error(yaml, "depth_white_m", "must differ");
}

TEST_F(WorldFileTest, MissingKey) {
  const fs::path p = write_yaml("image: good.png\norigin_m: [10, -5]\ndepth_black_m: 1\ndepth_white_m: 0\n");
  try {
    load_world(p);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "resolution_m");
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace devre::world
