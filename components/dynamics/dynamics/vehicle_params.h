#pragma once
// Vehicle parameters for the dynamics model (paper section 3.2.1, eq. 1-5), read from the vehicle
// file's `dynamics:` map and `thrusters:` list and validated once, at load.
//
// Frames: body frame {G} with its origin at the vehicle's reference point (for GARBI the centre of
// the envelope box), x forward, y starboard, z down. Earth frame {E} north-east-down, z = depth.
// Units: SI throughout (m, kg, s, N, rad); the unit is part of each field's name where it is one.
//
// The vehicle file is shared: the top-level keys name, description, sensors, sonar, hull and bottle
// belong to other components and are allowed but not read here. Any other unknown key is an error.
//
//   dynamics:
//     dimensions_m: [L, W, H]      envelope box, centred on the origin of {G}; > 0
//     mass_kg: m                   > 0
//     inertia_kgm2: [Ixx, Iyy, Izz] or [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]
//                                  about the centre of gravity, {G} axes; products are the
//                                  integrals of x*y dm etc. (Fossen's sign convention: the tensor
//                                  holds -Ixy off the diagonal); must be positive definite
//     cog_m: [x, y, z]             centre of gravity r_g in {G}, inside the envelope
//     cob_m: [x, y, z]             centre of buoyancy r_b in {G}, inside the envelope, above the
//                                  centre of gravity (z_b < z_g) so that roll and pitch are stable
//     displaced_volume_m3: V       > 0; buoyancy = water_density * gravity * V
//     water_density_kgm3: rho      [950, 1100]
//     gravity_mps2: g              [9.7, 9.9]
//     added_mass: [6]              positive magnitudes of the diagonal of M_A, i.e. -X_udot, -Y_vdot,
//                                  -Z_wdot (kg), -K_pdot, -M_qdot, -N_rdot (kg m^2); >= 0
//     damping_linear: [6]          -X_u .. -N_r (N s/m, N m s/rad); >= 0
//     damping_quadratic: [6]       -X_u|u| .. -N_r|r| (N s^2/m^2, N m s^2/rad^2); >= 0
//     damping_lift: [6]            optional, default 0: damping that grows with the surge speed
//                                  (the hull's cross-flow lift), -Y_uv, -Z_uw, -M_uq, -N_ur in
//                                  Fossen's notation: axis i feels -lift_i |u_r| nu_r_i (kg/m for
//                                  sway and heave, kg m for the rotations), nothing at rest; >= 0;
//                                  the surge entry must be 0 (surge drag is damping_quadratic)
//     current_E_mps: [3]           optional, constant water current in {E}; default 0; each in [-5, 5]
//     dt_s: dt                     integration step; (0, 0.1]
//   thrusters:                     1 to kMaxThrusters enabled entries, in command order
//     - name: text                 unique
//       position_m: [x, y, z]      propeller centre in {G}, inside the envelope
//       direction: [x, y, z]       direction of positive thrust in {G}; unit length within 1e-3
//                                  (normalised at load)
//       gain_n_per_radps2: k       thrust_N = k * omega * |omega|; > 0
//       max_omega_radps: w         propeller speed limit, both directions; > 0
//       max_slew_radps2: a         propeller acceleration limit; > 0
//       enabled: true              optional; a disabled thruster is validated but left out of B and
//                                  of the command vector (e.g. GARBI's optional lateral thruster)

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "devre/runtime/config.h"
#include "devre/units.h"

namespace devre::dynamics {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Fixed thruster capacity, so that per-thruster vectors and B have a fixed size and a step never
// allocates. Entries at index >= the vehicle's thruster count are ignored (and kept at zero).
inline constexpr int kMaxThrusters = 8;
using ThrusterVector = Eigen::Matrix<double, kMaxThrusters, 1>;
using ThrusterMatrix = Eigen::Matrix<double, 6, kMaxThrusters>;  // B, unused columns zero

struct ThrusterParams {
  std::string name;
  Eigen::Vector3d position_G_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_G = Eigen::Vector3d::UnitX();  // unit vector
  double gain_n_per_radps2 = 0.0;                          // thrust_N = gain * omega * |omega|
  double max_omega_radps = 0.0;
  double max_slew_radps2 = 0.0;
};

// Terms of eq. 1 that tests switch off to isolate an invariant; not read from the vehicle file.
struct ModelTerms {
  bool coriolis = true;   // C_RB(nu) + C_A(nu_r)
  bool damping = true;    // D(nu_r)
  bool restoring = true;  // g(eta)
  // The water surface at z = 0: the hull's submerged fraction (of the envelope's height H, its
  // centre at depth z: clamp((z + H/2) / H, 0, 1)) scales the buoyancy and the thrust (a
  // propeller out of the water pushes nothing), so a buoyant vehicle floats with its top at the
  // surface and cannot leave the water.
  bool surface = true;
};

using devre::kDeepestOceanM;  // devre/units.h

struct VehicleParams {
  Eigen::Vector3d dimensions_m = Eigen::Vector3d::Ones();  // envelope L, W, H
  double mass_kg = 0.0;
  Eigen::Matrix3d inertia_cg_kgm2 = Eigen::Matrix3d::Identity();  // about the CG, {G} axes
  Eigen::Vector3d cog_G_m = Eigen::Vector3d::Zero();              // r_g
  Eigen::Vector3d cob_G_m = Eigen::Vector3d::Zero();              // r_b
  double buoyancy_n = 0.0;                                        // rho g V
  double gravity_mps2 = 9.81;
  double water_density_kgm3 = 1025.0;
  Vector6d added_mass = Vector6d::Zero();         // diagonal of M_A (kg, kg m^2), >= 0
  Vector6d damping_linear = Vector6d::Zero();     // N s/m, N m s/rad
  Vector6d damping_quadratic = Vector6d::Zero();  // N s^2/m^2, N m s^2/rad^2
  Vector6d damping_lift = Vector6d::Zero();       // per |u_r|: kg/m (sway, heave), kg m (rotations); [0] = 0
  Eigen::Vector3d current_E_mps = Eigen::Vector3d::Zero();
  double dt_s = 0.01;
  // The vehicle's maximum operating depth (the file's top-level max_depth_m; GARBI: 200 m, the
  // paper): missions and set points deeper than it are refused when the scenario is checked.
  // Without the key: the deepest ocean.
  double max_depth_m = kDeepestOceanM;
  // The air system, for the virtual bottle-pressure sensor: hull.volume_m3 (the air space kept at
  // ambient pressure), bottle.volume_m3 and bottle.initial_pressure_bar; absent without the key.
  std::optional<double> hull_volume_m3, bottle_volume_m3, bottle_initial_pressure_bar;
  std::vector<ThrusterParams> thrusters;  // enabled thrusters, command order
  ModelTerms terms;

  double weight_n() const { return mass_kg * gravity_mps2; }
};

// Reads and validates the vehicle file's root node (the map holding `dynamics:` and `thrusters:`).
// Throws ConfigError "FILE:LINE:COL: KEY: problem" at the first bad value: a missing or unknown key,
// a non-finite or out-of-range number, a thruster outside the envelope, an inertia tensor or mass
// matrix M_RB + M_A that is not positive definite.
VehicleParams load_vehicle(const ConfigNode& vehicle);
VehicleParams load_vehicle_file(const std::filesystem::path& path);

// M_RB (Fossen 2011 eq. 3.44) for a rigid body with its CG at r_g: [m I, -m S(r_g); m S(r_g), I_o]
// with I_o = I_g - m S(r_g)^2 (parallel axes), about the origin of {G}.
Matrix6d rigid_body_mass_matrix(const VehicleParams& params);
// M_A = diag(added_mass).
Matrix6d added_mass_matrix(const VehicleParams& params);

}  // namespace devre::dynamics
