#pragma once
// World files: a grayscale PNG drawn as a map view (north up, east right, see height_map.h) plus
// a YAML file that says where the picture lies and what its gray levels mean:
//
//   name: dock                      # optional, default: the YAML file's stem
//   description: ...                # optional
//   image: dock.png                 # relative to the YAML file; 8 or 16 bit grayscale
//   resolution_m: 0.1               # metres per pixel, > 0
//   origin_m: [80.0, -20.0]         # {E} (x north, y east) of pixel (0, 0)'s outer corner = the
//                                   # north-west (top-left) corner of the map [m]
//   depth_black_m: 10.0             # depth (positive down) that black (gray 0) stands for [m]
//   depth_white_m: -2.0             # depth that white (255 or 65535) stands for [m]; gray levels
//                                   # in between are linear; depth <= 0 is dry land / an obstacle
//   start_m: [0.0, 0.0]             # optional, default [0, 0]: the vehicle start (x, y) in {E};
//                                   # must lie on the map and in water
//
// Every problem is a devre::ConfigError "FILE:LINE:COL: KEY: problem" (unknown key, missing or
// corrupt image, colour image, resolution <= 0, equal black/white depths, start off the map or on
// dry land). worlds/README.md tells how to draw a new world.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "devre/runtime/config.h"
#include "world/height_map.h"

namespace devre::world {

struct World {
  std::string name;
  std::string description;
  std::filesystem::path image_path;  // resolved, absolute or relative to the working directory
  double depth_black_m = 0.0;
  double depth_white_m = 0.0;
  Vec2 start_E_m = Vec2::Zero();  // vehicle start (x, y) in {E} [m]
  HeightMap map;
};

// Loads and validates a world YAML file and the image it names.
World load_world(const std::filesystem::path& yaml_path);
// The same for a world section that is already parsed (its file is the one paths resolve against).
World load_world(const ConfigNode& node);

// Gray image -> depths. `gray` must be CV_8UC1 or CV_16UC1 (throws std::invalid_argument
// otherwise); depth = depth_black_m + (depth_white_m - depth_black_m) * gray / gray_max.
HeightMap height_map_from_image(const cv::Mat& gray, double resolution_m, const Vec2& origin_E_m,
                                double depth_black_m, double depth_white_m);
// Depths -> gray image of `cv_depth` CV_8U or CV_16U (the inverse of the above, rounded to the
// nearest gray level and saturated at black and white). For tools that generate worlds.
cv::Mat image_from_height_map(const HeightMap& map, int cv_depth, double depth_black_m, double depth_white_m);

}  // namespace devre::world
