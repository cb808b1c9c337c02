#pragma once
// The mapper's core (no DDS): a local occupancy grid in the horizontal plane built from sonar
// readings and the vehicle's navigation pose, as the local map of the paper's Fig. 7d.
//
// Reads: sonar beams already placed in {E} (SonarBeam2D: apex, axis azimuth, half aperture, axial
// range). Writes: log-odds per cell, occupancy 0..100 / 255 unknown (the map/local layout), and a
// picture (free white, occupied black, unknown grey, the vehicle's track in colour).
//
// Layout (as world::LocalMap in idl/world.idl): cell (i, j) covers x in [origin_x + i res, +res),
// y in [origin_y + j res, +res), {E} x north, y east; stored row major with i along x, index
// i * size_y + j. origin is the south-west corner (smallest x and y).
//
// Beam model. The sonar reports the axial distance r of the nearest impact inside its cone
// (paper section 3.2.2), so in the horizontal plane, with a the beam axis and d the vector from the
// apex to a cell centre, a cell is inside the beam when the angle between d and a is at most the
// half aperture (plus half a cell seen from the apex, so thin beams still cover the cells they
// cross), and its axial distance is d . a:
//   echo at r:   axial < r - thickness/2                  free      (log_odds += miss)
//                |axial - r| <= thickness/2               the chord: occupied (log_odds += hit)
//   no echo:     axial < max_range (if no_echo_is_free)   free
//   blanked:     nothing (something closer than min_range, position unknown)
// The occupied set of one echo is the chord of the cone at r (the locus of axial distance r), not
// an arc: for the axial reading that is where the impact can be. The impact is on one cell of the
// chord only, so a chord cell that earlier beams found confidently free (log-odds below
// free_confidence * min) is not given the hit while other chord cells are candidates, and the hit
// is shared among the candidates (each gets hit * min(1, spread_cells / candidates)): a wall seen
// obliquely, whose chords stick out into the water beside it, is then drawn as the wall and not as
// a comb of chords, and cells many beams agree on outgrow those a single chord crossed. Every
// cell's log-odds is clamped to [min, max]; a cell never touched is unknown.

#include <Eigen/Core>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

namespace devre::world {

struct LogOddsParams {
  double hit = 0.85;            // added to a cell where an echo came from, > 0
  double miss = -0.4;           // added to a cell the beam crossed freely, < 0
  double min = -2.0;            // clamp, < 0
  double max = 3.5;             // clamp, > 0
  double thickness_m = 0.0;     // of the occupied band along the axis [m]; <= 0: 1.5 cells
  bool no_echo_is_free = true;  // a beam without echo clears its cone up to max range
  // A cell whose log-odds is below free_confidence * min counts as confidently free, (0, 1].
  double free_confidence = 0.5;
  // One echo's hit is shared by the chord's candidate cells: each gets hit * min(1, spread_cells /
  // candidates), so a wall that many beams agree on grows faster than a stray chord, >= 1.
  double spread_cells = 8.0;

  void validate() const;  // throws std::invalid_argument naming the field
};

// One reading of one transducer in the horizontal plane of {E}.
struct SonarBeam2D {
  enum class Kind { kEcho, kNoEcho, kBlanked };
  Kind kind = Kind::kNoEcho;
  Eigen::Vector2d apex_E_m = Eigen::Vector2d::Zero();  // (x, y) of the transducer [m]
  double azimuth_rad = 0.0;                            // axis direction, clockwise from north (x towards y)
  double half_aperture_rad = 0.1;                      // half the cone's full aperture [rad]
  double range_m = 0.0;       // horizontal axial distance of the echo [m] (echo only)
  double max_range_m = 50.0;  // horizontal reach of the beam [m]
};

// A transducer reading as the sonar publishes it, with the vehicle's horizontal pose, turned into
// a SonarBeam2D: the axis and mount are rotated by the heading (roll and pitch taken as 0, which is
// all the navigation estimates), ranges are projected onto the horizontal plane by the axis'
// horizontal length. nullopt for a beam pointing mostly up or down (|axis z| > max_vertical):
// such a beam sees the bottom or the surface, not the walls the map is about.
struct BeamInput {
  bool echo = false, blanked = false;
  double range_m = 0.0;
  double max_range_m = 50.0;
  double aperture_deg = 10.0;
  Eigen::Vector3d mount_G_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_G = Eigen::Vector3d::UnitX();
};
std::optional<SonarBeam2D> beam_in_plane(const BeamInput& in, const Eigen::Vector2d& position_E_m,
                                         double heading_rad, double max_vertical = 0.7);

class OccupancyGrid {
 public:
  // `origin_E_m` is the south-west corner. Throws std::invalid_argument for sizes < 1, a
  // resolution that is not > 0 or non-finite values.
  OccupancyGrid(int size_x, int size_y, double resolution_m, const Eigen::Vector2d& origin_E_m,
                LogOddsParams params = {});
  // A grid of `extent_m` (x, y) centred on `centre_E_m`, rounded up to whole cells.
  static OccupancyGrid centred(const Eigen::Vector2d& centre_E_m, const Eigen::Vector2d& extent_m,
                               double resolution_m, LogOddsParams params = {});

  int size_x() const { return size_x_; }
  int size_y() const { return size_y_; }
  double resolution_m() const { return resolution_m_; }
  const Eigen::Vector2d& origin_E_m() const { return origin_E_m_; }
  const LogOddsParams& params() const { return params_; }

  // The cell (i, j) holding (x, y), or nullopt off the grid.
  std::optional<Eigen::Vector2i> cell_at(const Eigen::Vector2d& p_E_m) const;
  Eigen::Vector2d cell_center_E_m(int i, int j) const;

  bool known(int i, int j) const { return known_[index(i, j)] != 0; }
  float log_odds(int i, int j) const { return log_odds_[index(i, j)]; }
  double probability(int i, int j) const;
  // 0 (free) .. 100 (occupied), 255 unknown.
  std::uint8_t occupancy(int i, int j) const;
  // Every cell's occupancy in the LocalMap layout.
  std::vector<std::uint8_t> occupancy() const;
  std::size_t known_cells() const;

  // Applies one beam (see the beam model above). Returns the number of cells updated.
  std::size_t update(const SonarBeam2D& beam);
  std::uint64_t beams() const { return beams_; }

  // The map as a picture, north up and east right, at least `min_side_px` on its longer side:
  // free white, occupied black, unknown grey, log-odds in between as grey levels (min white, 0 mid
  // grey, max / 2 and above black), grid ticks in metres, the track in red with the start (green) and the
  // last position (blue), and `title`.
  cv::Mat render(const std::vector<Eigen::Vector2d>& track_E_m, const std::string& title,
                 int min_side_px = 800) const;

 private:
  std::size_t index(int i, int j) const {
    return static_cast<std::size_t>(i) * static_cast<std::size_t>(size_y_) + static_cast<std::size_t>(j);
  }
  void add(std::size_t k, double delta);

  int size_x_, size_y_;
  double resolution_m_;
  Eigen::Vector2d origin_E_m_;
  LogOddsParams params_;
  std::vector<float> log_odds_;
  std::vector<std::uint8_t> known_;
  std::uint64_t beams_ = 0;
  std::vector<std::size_t> chord_;  // scratch of update()
};

}  // namespace devre::world
