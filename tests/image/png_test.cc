// PNG reading and writing through libpng: every supported layout survives a round trip sample for
// sample, the bytes are reproducible, and bad files fail with the file's name. (That the byte
// order and channel order agree with other PNG writers is checked by shipped_worlds_test, which
// compares worlds/*.png, written by another encoder, with the ones devre_make_worlds draws.)
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <sstream>
#include <string>

#include "devre/image/png.h"

namespace {

namespace fs = std::filesystem;
using devre::image::PngError;
using devre::image::read_png;
using devre::image::write_png;

class PngTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("devre_png_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path dir_;
};

TEST_F(PngTest, EveryLayoutSurvivesARoundTrip) {
  cv::RNG rng(7);
  for (const int type : {CV_8UC1, CV_8UC2, CV_8UC3, CV_8UC4, CV_16UC1, CV_16UC3, CV_16UC4}) {
    cv::Mat image(37, 53, type);  // odd sizes: no row happens to align
    rng.fill(image, cv::RNG::UNIFORM, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
    const fs::path path = dir_ / ("t" + std::to_string(type) + ".png");
    write_png(path, image);
    const cv::Mat back = read_png(path);
    ASSERT_EQ(back.type(), type) << "type " << type;
    ASSERT_EQ(back.size(), image.size());
    EXPECT_EQ(cv::norm(back, image, cv::NORM_INF), 0.0) << "type " << type;
  }
}

TEST_F(PngTest, ANonContinuousRegionIsWrittenAsItsPixels) {
  cv::Mat big(40, 40, CV_8UC3, cv::Scalar(1, 2, 3));
  big(cv::Rect(5, 5, 10, 10)).setTo(cv::Scalar(200, 100, 50));
  const cv::Mat roi = big(cv::Rect(5, 5, 10, 10));
  ASSERT_FALSE(roi.isContinuous());
  write_png(dir_ / "roi.png", roi);
  const cv::Mat back = read_png(dir_ / "roi.png");
  ASSERT_EQ(back.size(), cv::Size(10, 10));
  EXPECT_EQ(back.at<cv::Vec3b>(9, 9), cv::Vec3b(200, 100, 50));
}

TEST_F(PngTest, TheSameImageGivesTheSameBytes) {
  cv::Mat image(64, 64, CV_16UC1);
  cv::RNG(3).fill(image, cv::RNG::UNIFORM, 0, 65536);
  write_png(dir_ / "a.png", image);
  write_png(dir_ / "b.png", image);
  EXPECT_EQ(bytes(dir_ / "a.png"), bytes(dir_ / "b.png"));
  EXPECT_GT(bytes(dir_ / "a.png").size(), 8u);
}

TEST_F(PngTest, AMissingFileNamesThePath) {
  try {
    read_png(dir_ / "nowhere.png");
    FAIL() << "no exception";
  } catch (const PngError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.png"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

TEST_F(PngTest, AFileThatIsNotAPngIsRefused) {
  std::ofstream(dir_ / "text.png") << "P5 2 2 255\n....";
  EXPECT_THROW(read_png(dir_ / "text.png"), PngError);
  std::ofstream(dir_ / "empty.png").close();
  EXPECT_THROW(read_png(dir_ / "empty.png"), PngError);
}

TEST_F(PngTest, ATruncatedPngIsCorruptNotACrash) {
  cv::Mat image(100, 100, CV_8UC1);
  cv::RNG(5).fill(image, cv::RNG::UNIFORM, 0, 256);
  write_png(dir_ / "whole.png", image);
  const std::string whole = bytes(dir_ / "whole.png");
  for (const std::size_t keep : {std::size_t{20}, whole.size() / 2, whole.size() - 13}) {
    std::ofstream(dir_ / "cut.png", std::ios::binary) << whole.substr(0, keep);
    try {
      read_png(dir_ / "cut.png");
      FAIL() << "kept " << keep << " of " << whole.size() << " bytes and no exception";
    } catch (const PngError& e) {
      EXPECT_NE(std::string(e.what()).find("cut.png: corrupt PNG"), std::string::npos) << e.what();
    }
  }
}

TEST_F(PngTest, UnsupportedImagesAndUnwritablePathsAreRefused) {
  EXPECT_THROW(write_png(dir_ / "f.png", cv::Mat(4, 4, CV_32FC1, cv::Scalar(0.5))), std::invalid_argument);
  EXPECT_THROW(write_png(dir_ / "e.png", cv::Mat()), std::invalid_argument);
  EXPECT_THROW(write_png(dir_ / "no" / "such" / "dir.png", cv::Mat(4, 4, CV_8UC1, cv::Scalar(1))), PngError);
}

}  // namespace
