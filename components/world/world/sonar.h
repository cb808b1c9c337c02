#pragma once
// Sonar cone model, the paper's graphical method (section 3.2.2): each transducer is a cone of
// full aperture beta; the points of the cone are explored for impacts with the world, and the
// reading is the axial distance of the nearest impact (its distance projected onto the beam
// axis). Noise is not applied here (see sonar_noise.h), so this is the ideal reading.
//
// Reads: a RayTracer over the world and the vehicle pose. Writes: one SonarReading per call.
// Frames: {E} earth (x north, y east, z down); {G} body (x forward, y starboard, z down), as in
// the paper. Pose angles are roll, pitch, yaw [rad] (Fossen's ZYX convention): the body-to-earth
// rotation is R = Rz(yaw) * Ry(pitch) * Rx(roll), and it is applied to the mount and the axis.
//
// The cone is sampled by a fixed, deterministic set of rays: the axis, plus `rings` rings at
// half-angles alpha_i = (i / rings) * aperture / 2, i = 1..rings (the outermost ring lies exactly on
// the cone's edge), each of `rays_per_ring` rays evenly spaced in azimuth. Azimuth 0 is the side
// of the axis towards body +z (down), or towards body +x when the axis is vertical. Inner rings
// alternate a half-step azimuth offset, the outermost has none (so with rays_per_ring a multiple
// of 4 the edge rays lie in the axis' vertical and horizontal planes).
//
// Each ray is traced to max_range_m / cos(alpha), so that every impact whose axial distance is
// within max_range_m is found.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "devre/runtime/config.h"
#include "world/ray_tracer.h"

namespace devre::world {

struct Transducer {
  Eigen::Vector3d mount_G_m = Eigen::Vector3d::Zero();  // position in {G} [m]
  Eigen::Vector3d axis_G = Eigen::Vector3d::UnitX();    // beam axis in {G}, unit (normalised on use)
  double aperture_deg = 10.0;                           // full cone aperture beta, (0, 170] [deg]
  double min_range_m = 0.3;                             // blanking distance, >= 0 [m]
  double max_range_m = 50.0;                            // > min_range_m [m]

  // Throws std::invalid_argument naming the field that is out of range.
  void validate() const;
  // Reads the keys config_keys() (all optional, the defaults above) from `node`; errors are
  // ConfigErrors at the key. Does not reject unknown keys: the caller owns the section and calls
  // node.allow_keys() with these keys and its own.
  static Transducer from_config(const ConfigNode& node);
  static std::vector<std::string> config_keys();  // mount_G_m, axis_G, aperture_deg, min/max_range_m
};

struct ConeSampling {
  int rings = 3;          // rings around the axis, >= 1 (0 = the axis ray alone)
  int rays_per_ring = 8;  // rays per ring, >= 1

  void validate() const;  // throws std::invalid_argument
  // Keys config_keys() = rings, rays_per_ring (optional); as Transducer::from_config.
  static ConeSampling from_config(const ConfigNode& node);
  static std::vector<std::string> config_keys();
};

// Vehicle pose in {E}.
struct Pose {
  Eigen::Vector3d r_E_m = Eigen::Vector3d::Zero();      // position of the {G} origin [m]
  Eigen::Vector3d theta_rad = Eigen::Vector3d::Zero();  // roll, pitch, yaw [rad]
};

// Body-to-earth rotation ^E R_G of eq. 4 for roll, pitch, yaw (Fossen, ZYX).
Eigen::Matrix3d rotation_G_to_E(const Eigen::Vector3d& theta_rad);

enum class EchoStatus {
  kEcho,     // range_m is the axial distance to the nearest impact
  kNoEcho,   // nothing within max_range_m
  kBlanked,  // the nearest impact is closer than min_range_m
};

struct SonarReading {
  EchoStatus status = EchoStatus::kNoEcho;
  double range_m = 0.0;        // axial distance of the nearest impact [m] (echo, blanked)
  double slant_range_m = 0.0;  // distance along the ray that found it [m]
  Eigen::Vector3d hit_E_m = Eigen::Vector3d::Zero();  // the impact point in {E} [m]
};

// One transducer with its precomputed ray fan. Immutable after construction; measure() does not
// allocate and may be called from several threads at once.
class SonarBeam {
 public:
  // Validates both (std::invalid_argument).
  SonarBeam(const Transducer& transducer, const ConeSampling& sampling);

  const Transducer& transducer() const { return transducer_; }
  int ray_count() const { return static_cast<int>(directions_G_.size()); }
  // Unit ray directions in {G}; entry 0 is the axis.
  const std::vector<Eigen::Vector3d>& directions_G() const { return directions_G_; }
  // cos of each ray's angle to the axis (its axial fraction).
  const std::vector<double>& axial_cos() const { return axial_cos_; }

  // The ideal (noise-free) reading for the vehicle at `pose`.
  SonarReading measure(const RayTracer& tracer, const Pose& pose) const;

 private:
  Transducer transducer_;
  Eigen::Vector3d axis_G_;  // normalised
  std::vector<Eigen::Vector3d> directions_G_;
  std::vector<double> axial_cos_;
};

}  // namespace devre::world
