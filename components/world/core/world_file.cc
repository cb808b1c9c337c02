#include "world/world_file.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "devre/image/png.h"

namespace devre::world {
namespace {

std::string extent_text(const HeightMap& map) {
  return "x in [" + format_number(map.x_min_m()) + ", " + format_number(map.x_max_m()) + "], y in [" +
         format_number(map.y_min_m()) + ", " + format_number(map.y_max_m()) + "]";
}

// Decodes the image named by `image` and checks that it is a single-channel 8 or 16 bit picture.
cv::Mat read_gray_image(const ConfigNode& node, const std::filesystem::path& path) {
  cv::Mat image;
  try {
    image = image::read_png(path);
  } catch (const image::PngError& e) {
    node.fail("image", std::string("cannot decode ") + e.what() + " (a world is a grayscale PNG)");
  }
  if (image.channels() != 1) {
    node.fail("image", path.string() + " is a colour image (" + std::to_string(image.channels()) +
                           " channels); a world must be a grayscale PNG, 8 or 16 bit (save it in "
                           "grayscale mode, without alpha and without a palette)");
  }
  if (image.depth() != CV_8U && image.depth() != CV_16U) {
    node.fail("image", path.string() + " has an unsupported pixel type; use an 8 or 16 bit grayscale PNG");
  }
  return image;
}

}  // namespace

HeightMap height_map_from_image(const cv::Mat& gray, double resolution_m, const Vec2& origin_E_m,
                                double depth_black_m, double depth_white_m) {
  if (gray.empty() || gray.channels() != 1 || (gray.depth() != CV_8U && gray.depth() != CV_16U)) {
    throw std::invalid_argument("height_map_from_image: need a non-empty CV_8UC1 or CV_16UC1 image");
  }
  const double gray_max = gray.depth() == CV_8U ? 255.0 : 65535.0;
  const double scale_m = (depth_white_m - depth_black_m) / gray_max;
  std::vector<float> depth_m(static_cast<std::size_t>(gray.rows) * static_cast<std::size_t>(gray.cols));
  std::size_t k = 0;
  for (int r = 0; r < gray.rows; ++r) {
    for (int c = 0; c < gray.cols; ++c) {
      const double level = gray.depth() == CV_8U ? gray.at<std::uint8_t>(r, c) : gray.at<std::uint16_t>(r, c);
      depth_m[k++] = static_cast<float>(depth_black_m + scale_m * level);
    }
  }
  return HeightMap(gray.rows, gray.cols, resolution_m, origin_E_m, std::move(depth_m));
}

cv::Mat image_from_height_map(const HeightMap& map, int cv_depth, double depth_black_m,
                              double depth_white_m) {
  if (cv_depth != CV_8U && cv_depth != CV_16U) {
    throw std::invalid_argument("image_from_height_map: cv_depth must be CV_8U or CV_16U");
  }
  if (depth_black_m == depth_white_m) throw std::invalid_argument("image_from_height_map: black == white");
  const double gray_max = cv_depth == CV_8U ? 255.0 : 65535.0;
  cv::Mat image(map.rows(), map.cols(), CV_MAKETYPE(cv_depth, 1));
  for (int r = 0; r < map.rows(); ++r) {
    for (int c = 0; c < map.cols(); ++c) {
      const double f =
          (static_cast<double>(map.depth_cell_m(r, c)) - depth_black_m) / (depth_white_m - depth_black_m);
      const double level = std::clamp(std::round(f * gray_max), 0.0, gray_max);
      if (cv_depth == CV_8U) {
        image.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(level);
      } else {
        image.at<std::uint16_t>(r, c) = static_cast<std::uint16_t>(level);
      }
    }
  }
  return image;
}

World load_world(const std::filesystem::path& yaml_path) {
  return load_world(ConfigNode::load_file(yaml_path));
}

World load_world(const ConfigNode& node) {
  if (!node.is_map()) node.fail("", "a world file must be a map of keys");
  node.allow_keys({"name", "description", "image", "resolution_m", "origin_m", "depth_black_m",
                   "depth_white_m", "start_m"});
  const std::string name = node.string_or("name", node.file().stem().string());
  const std::string description = node.string_or("description", "");
  const double resolution_m = node.number("resolution_m", Range::positive());
  const std::vector<double> origin = node.numbers("origin_m", 2);
  const double depth_black_m = node.number("depth_black_m");
  const double depth_white_m = node.number("depth_white_m");
  if (depth_black_m == depth_white_m) {
    node.fail("depth_white_m", "must differ from depth_black_m (" + format_number(depth_black_m) +
                                   "), else every gray level means the same depth");
  }
  const std::filesystem::path image_path = node.file_path("image");
  const cv::Mat image = read_gray_image(node, image_path);
  HeightMap map =
      height_map_from_image(image, resolution_m, Vec2(origin[0], origin[1]), depth_black_m, depth_white_m);

  Vec2 start_E_m = Vec2::Zero();
  if (node.has("start_m")) {
    const std::vector<double> start = node.numbers("start_m", 2);
    start_E_m = Vec2(start[0], start[1]);
    if (!map.contains(start_E_m.x(), start_E_m.y())) {
      node.fail("start_m", "start point (" + format_number(start[0]) + ", " + format_number(start[1]) +
                               ") lies outside the map (" + extent_text(map) + ")");
    }
  } else if (!map.contains(0.0, 0.0)) {
    node.fail("origin_m",
              "origin outside the map: the vehicle start (0, 0) (no start_m given) lies outside " +
                  extent_text(map) + "; move origin_m or give start_m");
  }
  const double start_depth_m = *map.depth_at(start_E_m.x(), start_E_m.y());
  if (start_depth_m <= 0.0) {
    node.fail(node.has("start_m") ? "start_m" : "origin_m",
              "the vehicle start (" + format_number(start_E_m.x()) + ", " + format_number(start_E_m.y()) +
                  ") is on dry land (bottom depth " + format_number(start_depth_m) + " m)");
  }
  return World{name, description, image_path, depth_black_m, depth_white_m, start_E_m, std::move(map)};
}

}  // namespace devre::world
