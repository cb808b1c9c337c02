#include "dynamics/vehicle_params.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <set>
#include <sstream>
#include <string>

#include "dynamics/kinematics.h"

namespace devre::dynamics {
namespace {

// Relative slack for the rigid-body triangle inequality: a lamina reaches equality (I1 + I2 = I3).
constexpr double kTriangleSlack = 1e-9;
// How far from unit length a thruster direction may be before it is taken for a typo.
constexpr double kUnitTolerance = 1e-3;

std::string format(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string format(const Eigen::Vector3d& v) {
  return "[" + format(v.x()) + ", " + format(v.y()) + ", " + format(v.z()) + "]";
}

Eigen::Vector3d vector3(const ConfigNode& node, std::string_view key, Range range = {}) {
  const std::vector<double> v = node.numbers(key, 3, range);
  return {v[0], v[1], v[2]};
}

// Six magnitudes that must not be negative; the message names Fossen's (negative) coefficient so
// that a value copied with Fossen's sign is recognised.
Vector6d magnitudes6(const ConfigNode& node, std::string_view key, const char* fossen_name) {
  const std::vector<double> v = node.numbers(key, 6);
  const std::vector<ConfigNode> items = node.child(key).items();
  Vector6d out;
  for (int i = 0; i < 6; ++i) {
    const std::size_t j = static_cast<std::size_t>(i);
    if (v[j] < 0.0) {
      items[j].fail("", "must be >= 0, got " + format(v[j]) + ": enter the magnitude -" + fossen_name +
                            " (Fossen's coefficients are negative)");
    }
    out(i) = v[j];
  }
  return out;
}

// Fails unless `p` lies in the envelope box of half sizes `half` centred on the origin of {G}.
void require_inside(const ConfigNode& node, std::string_view key, const Eigen::Vector3d& p,
                    const Eigen::Vector3d& half) {
  if ((p.cwiseAbs() - half).maxCoeff() > 1e-9) {
    node.fail(key, format(p) + " is outside the vehicle envelope +/-" + format(half) +
                       " (dynamics.dimensions_m / 2)");
  }
}

Eigen::Matrix3d read_inertia(const ConfigNode& dyn) {
  const std::string key = "inertia_kgm2";
  const std::vector<double> v = dyn.numbers(key);
  const ConfigNode node = dyn.child(key);
  if (v.size() != 3 && v.size() != 6) {
    node.fail("", "expected 3 numbers [Ixx, Iyy, Izz] or 6 [Ixx, Iyy, Izz, Ixy, Ixz, Iyz], got " +
                      std::to_string(v.size()));
  }
  const std::vector<ConfigNode> items = node.items();
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(v[i] > 0.0)) items[i].fail("", "moment of inertia must be > 0, got " + format(v[i]));
  }
  const double ixy = v.size() == 6 ? v[3] : 0.0;
  const double ixz = v.size() == 6 ? v[4] : 0.0;
  const double iyz = v.size() == 6 ? v[5] : 0.0;
  Eigen::Matrix3d inertia;
  inertia << v[0], -ixy, -ixz,  //
      -ixy, v[1], -iyz,         //
      -ixz, -iyz, v[2];
  const Eigen::Vector3d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();  // ascending
  if (!(ev(0) > 0.0)) {
    node.fail("", "inertia tensor about the centre of gravity is not positive definite (principal moments " +
                      format(ev) + ")");
  }
  if (ev(0) + ev(1) < ev(2) * (1.0 - kTriangleSlack)) {
    node.fail("",
              "principal moments " + format(ev) + " violate I1 + I2 >= I3, which every rigid body satisfies");
  }
  return inertia;
}

void read_thrusters(const ConfigNode& vehicle, const Eigen::Vector3d& half, VehicleParams& params) {
  const ConfigNode list = vehicle.child("thrusters");
  std::set<std::string> names;
  for (const ConfigNode& item : list.items()) {
    item.allow_keys({"name", "position_m", "direction", "gain_n_per_radps2", "max_omega_radps",
                     "max_slew_radps2", "enabled"});
    ThrusterParams t;
    t.name = item.string("name");
    if (!names.insert(t.name).second) item.fail("name", "duplicate thruster name '" + t.name + "'");
    t.position_G_m = vector3(item, "position_m");
    require_inside(item, "position_m", t.position_G_m, half);
    const Eigen::Vector3d d = vector3(item, "direction");
    if (std::abs(d.norm() - 1.0) > kUnitTolerance) {
      item.fail("direction", "must be a unit vector, |" + format(d) + "| = " + format(d.norm()));
    }
    t.direction_G = d.normalized();
    t.gain_n_per_radps2 = item.number("gain_n_per_radps2", Range::positive());
    t.max_omega_radps = item.number("max_omega_radps", Range::positive());
    t.max_slew_radps2 = item.number("max_slew_radps2", Range::positive());
    if (item.boolean_or("enabled", true)) params.thrusters.push_back(std::move(t));
  }
  if (params.thrusters.empty()) list.fail("", "no enabled thruster");
  if (params.thrusters.size() > static_cast<std::size_t>(kMaxThrusters)) {
    list.fail("", "at most " + std::to_string(kMaxThrusters) + " enabled thrusters, got " +
                      std::to_string(params.thrusters.size()));
  }
}

}  // namespace

Matrix6d rigid_body_mass_matrix(const VehicleParams& params) {
  const double m = params.mass_kg;
  const Eigen::Matrix3d s = skew(params.cog_G_m);
  Matrix6d m_rb;
  m_rb.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
  m_rb.topRightCorner<3, 3>() = -m * s;
  m_rb.bottomLeftCorner<3, 3>() = m * s;
  m_rb.bottomRightCorner<3, 3>() = params.inertia_cg_kgm2 - m * s * s;  // I_o = I_g - m S(r_g)^2
  return m_rb;
}

Matrix6d added_mass_matrix(const VehicleParams& params) {
  return params.added_mass.asDiagonal();
}

VehicleParams load_vehicle(const ConfigNode& vehicle) {
  vehicle.allow_keys(
      {"name", "description", "max_depth_m", "dynamics", "thrusters", "sensors", "sonar", "hull", "bottle"});
  const ConfigNode dyn = vehicle.child("dynamics");
  dyn.allow_keys({"dimensions_m", "mass_kg", "inertia_kgm2", "cog_m", "cob_m", "displaced_volume_m3",
                  "water_density_kgm3", "gravity_mps2", "added_mass", "damping_linear", "damping_quadratic",
                  "damping_lift", "current_E_mps", "dt_s"});

  VehicleParams p;
  p.dimensions_m = vector3(dyn, "dimensions_m", Range::positive());
  const Eigen::Vector3d half = 0.5 * p.dimensions_m;
  p.mass_kg = dyn.number("mass_kg", Range::positive());
  p.inertia_cg_kgm2 = read_inertia(dyn);
  p.cog_G_m = vector3(dyn, "cog_m");
  require_inside(dyn, "cog_m", p.cog_G_m, half);
  p.cob_G_m = vector3(dyn, "cob_m");
  require_inside(dyn, "cob_m", p.cob_G_m, half);
  if (!(p.cob_G_m.z() < p.cog_G_m.z())) {
    dyn.fail("cob_m", "the centre of buoyancy must be above the centre of gravity (cob z < cog z = " +
                          format(p.cog_G_m.z()) + ", z down) for passive roll and pitch stability");
  }
  const double volume_m3 = dyn.number("displaced_volume_m3", Range::positive());
  p.water_density_kgm3 = dyn.number("water_density_kgm3", Range::between(950.0, 1100.0));
  p.gravity_mps2 = dyn.number("gravity_mps2", Range::between(9.7, 9.9));
  p.buoyancy_n = p.water_density_kgm3 * p.gravity_mps2 * volume_m3;
  p.added_mass = magnitudes6(dyn, "added_mass", "X_udot etc.");
  p.damping_linear = magnitudes6(dyn, "damping_linear", "X_u etc.");
  p.damping_quadratic = magnitudes6(dyn, "damping_quadratic", "X_u|u| etc.");
  if (dyn.has("damping_lift")) {
    p.damping_lift = magnitudes6(dyn, "damping_lift", "Y_uv etc.");
    if (p.damping_lift(0) != 0.0) {
      dyn.child("damping_lift").items()[0].fail(
          "", "must be 0: surge has no lift term (its drag is damping_quadratic[0]), got " + format(p.damping_lift(0)));
    }
  }
  if (dyn.has("current_E_mps")) p.current_E_mps = vector3(dyn, "current_E_mps", Range::between(-5.0, 5.0));
  p.dt_s = dyn.number("dt_s", Range{0.0, 0.1, true});

  // M_RB is positive definite when the inertia tensor is (its Schur complement is I_g) and M_A >= 0
  // keeps it so; the factorisation check stays as the guard the model relies on.
  const Eigen::LLT<Matrix6d> llt(rigid_body_mass_matrix(p) + added_mass_matrix(p));
  if (llt.info() != Eigen::Success) dyn.fail("added_mass", "mass matrix M_RB + M_A is not positive definite");

  p.max_depth_m = vehicle.number_or("max_depth_m", kDeepestOceanM, Range{0.0, kDeepestOceanM, true});
  const auto optional_positive = [](const std::optional<ConfigNode>& section, const char* key) -> std::optional<double> {
    if (!section || !section->has(key)) return std::nullopt;
    return section->number(key, Range::positive());
  };
  if (const auto hull = vehicle.find("hull")) hull->allow_keys({"volume_m3"});
  if (const auto bottle = vehicle.find("bottle")) bottle->allow_keys({"volume_m3", "initial_pressure_bar"});
  p.hull_volume_m3 = optional_positive(vehicle.find("hull"), "volume_m3");
  p.bottle_volume_m3 = optional_positive(vehicle.find("bottle"), "volume_m3");
  p.bottle_initial_pressure_bar = optional_positive(vehicle.find("bottle"), "initial_pressure_bar");
  read_thrusters(vehicle, half, p);
  return p;
}

VehicleParams load_vehicle_file(const std::filesystem::path& path) {
  return load_vehicle(ConfigNode::load_file(path));
}

}  // namespace devre::dynamics
