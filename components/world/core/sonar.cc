#include "world/sonar.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "devre/units.h"

namespace devre::world {
namespace {

constexpr double kMaxApertureDeg = 170.0;  // beyond that max_range / cos(alpha) explodes

Eigen::Vector3d vector3(const ConfigNode& node, std::string_view key, const Eigen::Vector3d& fallback) {
  if (!node.has(key)) return fallback;
  const std::vector<double> v = node.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

}  // namespace

void Transducer::validate() const {
  if (!mount_G_m.allFinite()) throw std::invalid_argument("Transducer.mount_G_m: not finite");
  if (!axis_G.allFinite() || axis_G.norm() < 1e-9) {
    throw std::invalid_argument("Transducer.axis_G: must be a finite non-zero vector");
  }
  if (!(aperture_deg > 0.0 && aperture_deg <= kMaxApertureDeg)) {
    throw std::invalid_argument("Transducer.aperture_deg: " + std::to_string(aperture_deg) +
                                " out of range (0, 170]");
  }
  if (!(min_range_m >= 0.0) || !std::isfinite(min_range_m)) {
    throw std::invalid_argument("Transducer.min_range_m: " + std::to_string(min_range_m) + " must be >= 0");
  }
  if (!(max_range_m > min_range_m) || !std::isfinite(max_range_m)) {
    throw std::invalid_argument("Transducer.max_range_m: " + std::to_string(max_range_m) +
                                " must be finite and > min_range_m");
  }
}

Transducer Transducer::from_config(const ConfigNode& node) {
  Transducer t;
  t.mount_G_m = vector3(node, "mount_G_m", t.mount_G_m);
  t.axis_G = vector3(node, "axis_G", t.axis_G);
  if (t.axis_G.norm() < 1e-9) node.fail("axis_G", "must be a non-zero vector");
  t.axis_G.normalize();
  t.aperture_deg = node.number_or("aperture_deg", t.aperture_deg, {0.0, kMaxApertureDeg, true});
  t.min_range_m = node.number_or("min_range_m", t.min_range_m, Range::at_least(0.0));
  t.max_range_m = node.number_or("max_range_m", t.max_range_m, Range::positive());
  if (!(t.max_range_m > t.min_range_m)) {
    node.fail("max_range_m", "must be greater than min_range_m (" + std::to_string(t.min_range_m) + ")");
  }
  return t;
}

std::vector<std::string> Transducer::config_keys() {
  return {"mount_G_m", "axis_G", "aperture_deg", "min_range_m", "max_range_m"};
}

void ConeSampling::validate() const {
  if (rings < 0) throw std::invalid_argument("ConeSampling.rings: must be >= 0");
  if (rays_per_ring < 1) throw std::invalid_argument("ConeSampling.rays_per_ring: must be >= 1");
}

ConeSampling ConeSampling::from_config(const ConfigNode& node) {
  ConeSampling s;
  s.rings = static_cast<int>(node.integer_or("rings", s.rings, Range::between(0, 64)));
  s.rays_per_ring =
      static_cast<int>(node.integer_or("rays_per_ring", s.rays_per_ring, Range::between(1, 1024)));
  return s;
}

std::vector<std::string> ConeSampling::config_keys() {
  return {"rings", "rays_per_ring"};
}

Eigen::Matrix3d rotation_G_to_E(const Eigen::Vector3d& theta_rad) {
  return (Eigen::AngleAxisd(theta_rad.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(theta_rad.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(theta_rad.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

SonarBeam::SonarBeam(const Transducer& transducer, const ConeSampling& sampling) : transducer_(transducer) {
  transducer_.validate();
  sampling.validate();
  axis_G_ = transducer_.axis_G.normalized();
  // Azimuth reference: body down projected off the axis, or body forward for a vertical axis.
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitZ() - axis_G_.z() * axis_G_;
  if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitX() - axis_G_.x() * axis_G_;
  e1.normalize();
  const Eigen::Vector3d e2 = axis_G_.cross(e1);

  const double half_aperture_rad = 0.5 * deg_to_rad(transducer_.aperture_deg);
  directions_G_.push_back(axis_G_);
  axial_cos_.push_back(1.0);
  for (int ring = 1; ring <= sampling.rings; ++ring) {
    // ring == rings is exactly the cone's edge.
    const double alpha = half_aperture_rad * ring / sampling.rings;
    const double phase = ((sampling.rings - ring) % 2) * kPi / sampling.rays_per_ring;
    for (int k = 0; k < sampling.rays_per_ring; ++k) {
      const double phi = phase + 2.0 * kPi * k / sampling.rays_per_ring;
      const Eigen::Vector3d d =
          std::cos(alpha) * axis_G_ + std::sin(alpha) * (std::cos(phi) * e1 + std::sin(phi) * e2);
      directions_G_.push_back(d.normalized());
      axial_cos_.push_back(std::cos(alpha));
    }
  }
}

SonarReading SonarBeam::measure(const RayTracer& tracer, const Pose& pose) const {
  const Eigen::Matrix3d R = rotation_G_to_E(pose.theta_rad);
  const Eigen::Vector3d origin_E_m = pose.r_E_m + R * transducer_.mount_G_m;
  SonarReading best;
  best.range_m = std::numeric_limits<double>::infinity();
  // The cone's rays go to the tracer in batches (its vectorised path), from fixed-size buffers on
  // the stack: no allocation per reading.
  constexpr std::size_t kChunk = 64;
  Ray rays[kChunk];
  RayHit hits[kChunk];
  for (std::size_t first = 0; first < directions_G_.size(); first += kChunk) {
    const std::size_t n = std::min(kChunk, directions_G_.size() - first);
    for (std::size_t k = 0; k < n; ++k) {
      rays[k].origin_E_m = origin_E_m.cast<float>();
      rays[k].direction_E = (R * directions_G_[first + k]).cast<float>();
      rays[k].max_range_m = static_cast<float>(transducer_.max_range_m / axial_cos_[first + k]);
    }
    tracer.trace_batch(rays, hits, n);
    for (std::size_t k = 0; k < n; ++k) {
      if (!hits[k].hit) continue;
      const double slant_m = hits[k].distance_m;
      const double axial_m = slant_m * axial_cos_[first + k];
      if (axial_m < best.range_m) {
        best.range_m = axial_m;
        best.slant_range_m = slant_m;
        best.hit_E_m = origin_E_m + slant_m * (R * directions_G_[first + k]);
      }
    }
  }
  if (!(best.range_m <= transducer_.max_range_m)) return SonarReading{};
  best.status = best.range_m < transducer_.min_range_m ? EchoStatus::kBlanked : EchoStatus::kEcho;
  return best;
}

}  // namespace devre::world
