// devre world render: a world file's map view (paper Fig. 4: depth colours and contour lines),
// optionally with a trajectory and a vertical section, as a PNG.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "devre/image/png.h"
#include "world/render.h"
#include "world/world_file.h"

namespace devre::cli {
namespace {

// Parses "a,b,..." into numbers; false if any item is not a finite number.
bool parse_numbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      return false;
    }
    if (item.find_first_not_of(" \t", used) != std::string::npos || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return !out.empty();
}

// "x,y;x,y,z;..." (';' or spaces between points).
bool parse_points(const std::string& text, std::vector<std::vector<double>>& out, std::string& bad) {
  out.clear();
  std::string t = text;
  for (char& c : t) {
    if (c == ';') c = ' ';
  }
  std::stringstream in(t);
  std::string point;
  while (in >> point) {
    std::vector<double> v;
    if (!parse_numbers(point, v) || (v.size() != 2 && v.size() != 3)) {
      bad = point;
      return false;
    }
    out.push_back(v);
  }
  return true;
}

// Up to two decimals, trailing zeros dropped: 0.1, -1.5, 9.39, 80.
std::string metres(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.2f", v);
  std::string s = text;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

}  // namespace

Action add_world(CLI::App& app) {
  app.require_subcommand(1);
  CLI::App* render =
      app.add_subcommand("render", "draw a world's map view with contour lines (paper Fig. 4) as a PNG");
  struct Options {
    std::string world;
    std::string output;
    std::string profile;
    double contour_m = 1.0;
    std::string trajectory;
    int size_px = 1000;
    std::string title;
  };
  auto o = std::make_shared<Options>();
  render->add_option("world", o->world, "world file (YAML beside its grayscale PNG, see worlds/README.md)")
      ->required();
  render->add_option("-o,--output", o->output, "PNG to write (default: <world file stem>_map.png here)");
  render->add_option(
      "--profile", o->profile,
      "X1,Y1,X2,Y2: also draw the vertical section from (X1, Y1) to (X2, Y2) in {E} [m] below the map");
  render->add_option("--contour", o->contour_m, "contour interval [m] (0: no contour lines)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  render->add_option("--trajectory", o->trajectory,
                     "'x,y;x,y;...': a polyline in {E} [m] drawn in red; points given as x,y,z are also\n"
                     "projected onto the --profile section");
  render->add_option("--size", o->size_px, "longer side of the map area [px]")
      ->check(CLI::Range(64, 20000))
      ->capture_default_str();
  render->add_option("--title", o->title, "title above the map (default: the world's name and description)");
  render->footer(
      "Example: devre world render worlds/dock.yaml -o dock_map.png --profile 35,-10,35,50 \\\n"
      "           --trajectory '0,0;35,10;35,33'\n"
      "Errors in the world file are one line, FILE:LINE:COL: KEY: problem, exit code 2.");
  return [o, render] {
    if (!render->parsed()) return 2;
    std::vector<double> profile;
    if (!o->profile.empty() && (!parse_numbers(o->profile, profile) || profile.size() != 4)) {
      std::cerr << "devre world render: --profile: '" << o->profile
                << "' is not X1,Y1,X2,Y2 (four numbers)\n";
      return 2;
    }
    std::vector<std::vector<double>> points;
    std::string bad;
    if (!parse_points(o->trajectory, points, bad)) {
      std::cerr << "devre world render: --trajectory: '" << bad << "' is not a point x,y or x,y,z\n";
      return 2;
    }
    std::optional<world::World> loaded;
    try {
      loaded.emplace(world::load_world(std::filesystem::path(o->world)));
    } catch (const ConfigError& e) {
      std::cerr << e.what() << '\n';
      return 2;
    }
    const world::World& w = *loaded;
    const world::HeightMap& map = w.map;
    std::cout << "world " << w.name << ": " << map.cols() << " x " << map.rows() << " cells of "
              << metres(map.resolution_m()) << " m, x " << metres(map.x_min_m()) << ".."
              << metres(map.x_max_m()) << " m, y " << metres(map.y_min_m()) << ".." << metres(map.y_max_m())
              << " m, depth " << metres(map.min_depth_m()) << ".." << metres(map.max_depth_m()) << " m\n";
    std::cout.flush();

    const std::filesystem::path output =
        o->output.empty()
            ? std::filesystem::path(std::filesystem::path(o->world).stem().string() + "_map.png")
            : std::filesystem::path(o->output);
    std::error_code ec;
    if (std::filesystem::equivalent(output, w.image_path, ec)) {
      std::cerr << "devre world render: " << output.string()
                << " is the world's own image; choose another -o\n";
      return 2;
    }

    world::RenderOptions ro;
    ro.max_side_px = o->size_px;
    ro.contour_interval_m = o->contour_m;
    ro.title = o->title.empty() ? w.name + (w.description.empty() ? "" : ": " + w.description) : o->title;
    ro.markers_E_m.push_back(w.start_E_m);
    std::vector<Eigen::Vector3d> trajectory_3d;
    for (const auto& p : points) {
      ro.trajectory_E_m.emplace_back(p[0], p[1]);
      if (p.size() == 3) trajectory_3d.emplace_back(p[0], p[1], p[2]);
    }
    cv::Mat image;
    try {
      world::MapFrame frame;
      image = world::render_map(map, ro, &frame);
      if (!profile.empty()) {
        const world::Vec2 a(profile[0], profile[1]), b(profile[2], profile[3]);
        // The section's line on the map, A to B.
        const cv::Scalar colour(0, 120, 255);
        const cv::Point pa = frame.to_px(a), pb = frame.to_px(b);
        cv::line(image, pa, pb, colour, 2, cv::LINE_AA);
        cv::putText(image, "A", pa + cv::Point(5, -5), cv::FONT_HERSHEY_SIMPLEX, 0.6, colour, 2, cv::LINE_AA);
        cv::putText(image, "B", pb + cv::Point(5, -5), cv::FONT_HERSHEY_SIMPLEX, 0.6, colour, 2, cv::LINE_AA);
        world::ProfileOptions po;
        po.width_px = std::max(64, frame.area_px.width);
        po.trajectory_E_m = trajectory_3d;
        const cv::Mat section = world::render_profile(map, a, b, po);
        cv::Mat both(image.rows + section.rows, std::max(image.cols, section.cols), CV_8UC3,
                     cv::Scalar(255, 255, 255));
        image.copyTo(both(cv::Rect(0, 0, image.cols, image.rows)));
        section.copyTo(both(cv::Rect(0, image.rows, section.cols, section.rows)));
        image = both;
      }
    } catch (const std::invalid_argument& e) {
      std::cerr << "devre world render: " << e.what() << '\n';
      return 2;
    }
    try {
      if (output.has_parent_path()) std::filesystem::create_directories(output.parent_path());
      image::write_png(output, image);
    } catch (const std::exception& e) {  // PngError, filesystem errors
      std::cerr << "devre world render: cannot write " << e.what() << '\n';
      return 1;
    }
    std::cout << "wrote " << output.string() << " (" << image.cols << " x " << image.rows << " px)\n";
    return 0;
  };
}

}  // namespace devre::cli
