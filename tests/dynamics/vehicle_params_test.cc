// Vehicle file loading: the shipped garbi.yaml, and each kind of bad input failing with a
// ConfigError that names the file, the line and the key.

#include "dynamics/vehicle_params.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "dynamics/vehicle_model.h"

namespace devre::dynamics {
namespace {

const char* const kPath = "/vehicles/test_vehicle.yaml";

// A small but complete vehicle file, GARBI-like, with foreign sections the loader must allow.
const char* const kVehicle = R"(name: test
description: a test vehicle
dynamics:
  dimensions_m: [1.3, 0.7, 0.9]
  mass_kg: 150
  inertia_kgm2: [16.25, 31.25, 27.25]
  cog_m: [0.0, 0.0, 0.10]
  cob_m: [0.0, 0.0, 0.0]
  displaced_volume_m3: 0.1468
  water_density_kgm3: 1025
  gravity_mps2: 9.81
  added_mass: [40.6, 122.9, 76.8, 0.24, 0.63, 1.84]
  damping_linear: [5.31, 29.6, 23.0, 24.6, 34.2, 3.39]
  damping_quadratic: [64.6, 359.8, 279.8, 11.2, 23.6, 26.8]
  dt_s: 0.01
thrusters:
  - name: left
    position_m: [-0.45, -0.30, 0.0]
    direction: [1.0, 0.0, 0.0]
    gain_n_per_radps2: 2.5e-3
    max_omega_radps: 180
    max_slew_radps2: 600
  - name: right
    position_m: [-0.45, 0.30, 0.0]
    direction: [1.0, 0.0, 0.0]
    gain_n_per_radps2: 2.5e-3
    max_omega_radps: 180
    max_slew_radps2: 600
hull:
  volume_m3: 0.06
bottle:
  volume_m3: 0.012
  initial_pressure_bar: 200
sensors:
  depth: {}
sonar:
  transducers: []
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "fixture has no '" << from << "'";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// 1-based line of the first occurrence of `needle`.
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << "no '" << needle << "'";
  int line = 1;
  for (std::size_t i = 0; i < at && i < text.size(); ++i) line += text[i] == '\n' ? 1 : 0;
  return line;
}

VehicleParams load(const std::string& text) {
  return load_vehicle(ConfigNode::load_string(text, kPath));
}

// Loads `text`, which must fail at `line` naming `key`; returns what() for further checks.
std::string expect_error(const std::string& text, const std::string& key, int line) {
  try {
    load(text);
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), kPath) << what;
    EXPECT_EQ(e.line(), line) << what;
    EXPECT_EQ(e.key(), key) << what;
    // The one-line form "FILE:LINE:COL: KEY: problem".
    EXPECT_EQ(what.rfind(std::string(kPath) + ":" + std::to_string(line) + ":", 0), 0u) << what;
    EXPECT_NE(what.find(": " + key + ": "), std::string::npos) << what;
    return what;
  }
  ADD_FAILURE() << "no ConfigError for key " << key;
  return "";
}

TEST(VehicleParams, LoadsTheFixtureAndAllowsForeignSections) {
  const VehicleParams p = load(kVehicle);
  EXPECT_EQ(p.mass_kg, 150.0);
  EXPECT_EQ(p.inertia_cg_kgm2.diagonal(), Eigen::Vector3d(16.25, 31.25, 27.25));
  EXPECT_TRUE(p.inertia_cg_kgm2.isDiagonal(0.0));
  EXPECT_EQ(p.buoyancy_n, 1025.0 * 9.81 * 0.1468);
  EXPECT_EQ(p.current_E_mps, Eigen::Vector3d::Zero());  // optional, defaults to still water
  ASSERT_EQ(p.thrusters.size(), 2u);
  EXPECT_EQ(p.thrusters[1].name, "right");
  EXPECT_EQ(p.thrusters[1].position_G_m, Eigen::Vector3d(-0.45, 0.30, 0.0));
}

TEST(VehicleParams, ShippedGarbiLoads) {
  const VehicleParams p = load_vehicle_file(DEVRE_SOURCE_DIR "/scenarios/vehicles/garbi.yaml");
  EXPECT_EQ(p.mass_kg, 150.0);
  EXPECT_EQ(p.dimensions_m, Eigen::Vector3d(1.3, 0.7, 0.9));
  EXPECT_EQ(p.dt_s, 0.01);
  // The lateral thruster is described but disabled: 4 in the command vector.
  ASSERT_EQ(p.thrusters.size(), 4u);
  EXPECT_EQ(p.thrusters[0].name, "port_horizontal");
  EXPECT_EQ(p.thrusters[3].name, "aft_vertical");
  // A few newtons of positive net buoyancy, CB above CG.
  EXPECT_GT(p.buoyancy_n - p.weight_n(), 2.0);
  EXPECT_LT(p.buoyancy_n - p.weight_n(), 10.0);
  EXPECT_LT(p.cob_G_m.z(), p.cog_G_m.z());
  EXPECT_NO_THROW(VehicleModel model(p));
}

TEST(VehicleParams, ProductsOfInertiaUseFossensSign) {
  const VehicleParams p =
      load(replaced(kVehicle, "[16.25, 31.25, 27.25]", "[16.25, 31.25, 27.25, 1.5, -0.5, 0.25]"));
  EXPECT_EQ(p.inertia_cg_kgm2(0, 1), -1.5);
  EXPECT_EQ(p.inertia_cg_kgm2(2, 0), 0.5);
  EXPECT_EQ(p.inertia_cg_kgm2(1, 2), -0.25);
}

TEST(VehicleParams, ThrusterDirectionIsNormalised) {
  const VehicleParams p =
      load(replaced(kVehicle, "direction: [1.0, 0.0, 0.0]", "direction: [0.7071, 0.7071, 0.0]"));
  EXPECT_NEAR(p.thrusters[0].direction_G.norm(), 1.0, 1e-15);
}

TEST(VehicleParams, NanIsRejected) {
  const std::string text = replaced(kVehicle, "mass_kg: 150", "mass_kg: .nan");
  const std::string what = expect_error(text, "dynamics.mass_kg", line_of(text, "mass_kg"));
  EXPECT_NE(what.find("finite"), std::string::npos) << what;
}

TEST(VehicleParams, InfinityInAListIsRejectedAtItsIndex) {
  const std::string text = replaced(kVehicle, "[5.31, 29.6, 23.0,", "[5.31, 29.6, .inf,");
  expect_error(text, "dynamics.damping_linear[2]", line_of(text, "damping_linear"));
}

TEST(VehicleParams, InfinityInAThrusterIsRejected) {
  const std::string text =
      replaced(kVehicle, "max_omega_radps: 180\n    max_slew_radps2: 600\n  - name: right",
               "max_omega_radps: -.inf\n    max_slew_radps2: 600\n  - name: right");
  expect_error(text, "thrusters[0].max_omega_radps", line_of(text, "-.inf"));
}

TEST(VehicleParams, InertiaThatIsNotPositiveDefiniteIsRejected) {
  // Principal moments 10 +/- 20 and 10: one is negative, so M_RB (whose Schur complement is I_g)
  // and M = M_RB + M_A are not positive definite.
  const std::string text = replaced(kVehicle, "[16.25, 31.25, 27.25]", "[10.0, 10.0, 10.0, 20.0, 0.0, 0.0]");
  const std::string what = expect_error(text, "dynamics.inertia_kgm2", line_of(text, "inertia_kgm2"));
  EXPECT_NE(what.find("positive definite"), std::string::npos) << what;
}

TEST(VehicleParams, InertiaOfNoRigidBodyIsRejected) {
  const std::string text = replaced(kVehicle, "[16.25, 31.25, 27.25]", "[1.0, 1.0, 5.0]");
  expect_error(text, "dynamics.inertia_kgm2", line_of(text, "inertia_kgm2"));
}

TEST(VehicleParams, NegativeAddedMassIsRejectedWithTheSignHint) {
  const std::string text = replaced(kVehicle, "[40.6, 122.9", "[-40.6, 122.9");
  const std::string what = expect_error(text, "dynamics.added_mass[0]", line_of(text, "added_mass"));
  EXPECT_NE(what.find("Fossen"), std::string::npos) << what;
}

TEST(VehicleParams, LiftDampingIsOptionalAndHasNoSurgeTerm) {
  EXPECT_EQ(load(kVehicle).damping_lift, Vector6d::Zero());  // absent: no lift
  const std::string with_lift = replaced(kVehicle, "  damping_quadratic:", "  damping_lift: [0, 652.1, 394.5, 0, 55.6, 91.8]\n  damping_quadratic:");
  EXPECT_EQ(load(with_lift).damping_lift(5), 91.8);
  const std::string surge = replaced(with_lift, "damping_lift: [0,", "damping_lift: [5,");
  std::string what = expect_error(surge, "dynamics.damping_lift[0]", line_of(surge, "damping_lift"));
  EXPECT_NE(what.find("surge has no lift"), std::string::npos) << what;
  const std::string negative = replaced(with_lift, "652.1", "-652.1");
  what = expect_error(negative, "dynamics.damping_lift[1]", line_of(negative, "damping_lift"));
  EXPECT_NE(what.find("Fossen"), std::string::npos) << what;
  const std::string nan = replaced(with_lift, "91.8]", ".nan]");
  expect_error(nan, "dynamics.damping_lift[5]", line_of(nan, "damping_lift"));
}

TEST(VehicleParams, MissingCoefficientIsNamed) {
  const std::string text =
      replaced(kVehicle, "  damping_quadratic: [64.6, 359.8, 279.8, 11.2, 23.6, 26.8]\n", "");
  // Reported where the map that lacks it is (the `dynamics:` entry).
  const int line = ConfigNode::load_string(text, kPath).child("dynamics").line();
  EXPECT_GE(line, line_of(text, "dynamics:"));
  EXPECT_LE(line, line_of(text, "dynamics:") + 1);
  const std::string what = expect_error(text, "dynamics.damping_quadratic", line);
  EXPECT_NE(what.find("missing"), std::string::npos) << what;
}

TEST(VehicleParams, MissingThrustersAreNamed) {
  std::string text = kVehicle;
  text = text.substr(0, text.find("thrusters:")) + text.substr(text.find("hull:"));
  expect_error(text, "thrusters", ConfigNode::load_string(text, kPath).line());
}

TEST(VehicleParams, UnknownKeysAreRejected) {
  std::string text = replaced(kVehicle, "  mass_kg: 150\n", "  mass_kg: 150\n  mass_kgg: 3\n");
  expect_error(text, "dynamics.mass_kgg", line_of(text, "mass_kgg"));

  text = replaced(kVehicle, "hull:", "colour: yellow\nhull:");
  expect_error(text, "colour", line_of(text, "colour"));

  text = replaced(kVehicle, "    max_slew_radps2: 600\n  - name: right",
                  "    max_slew_radps2: 600\n    diameter_m: 0.13\n  - name: right");
  expect_error(text, "thrusters[0].diameter_m", line_of(text, "diameter_m"));
}

TEST(VehicleParams, ThrusterGeometryIsChecked) {
  std::string text = replaced(kVehicle, "[-0.45, -0.30, 0.0]", "[-0.90, -0.30, 0.0]");  // 1.3 m long
  expect_error(text, "thrusters[0].position_m", line_of(text, "-0.90"));

  text = replaced(kVehicle, "direction: [1.0, 0.0, 0.0]", "direction: [1.0, 0.5, 0.0]");
  expect_error(text, "thrusters[0].direction", line_of(text, "0.5, 0.0]"));

  text = replaced(kVehicle, "name: right", "name: left");
  expect_error(text, "thrusters[1].name", line_of(text, "- name: left\n    position_m: [-0.45, 0.30"));
}

TEST(VehicleParams, DisabledThrusterIsValidatedButLeftOut) {
  const std::string extra =
      "  - name: lateral\n    position_m: [0.0, 0.0, 0.10]\n    direction: [0.0, 1.0, 0.0]\n"
      "    gain_n_per_radps2: 2.5e-3\n    max_omega_radps: 180\n    max_slew_radps2: 600\n"
      "    enabled: false\nhull:";
  std::string text = replaced(kVehicle, "hull:", extra);
  EXPECT_EQ(load(text).thrusters.size(), 2u);
  text = replaced(
      text, "gain_n_per_radps2: 2.5e-3\n    max_omega_radps: 180\n    max_slew_radps2: 600\n    enabled",
      "gain_n_per_radps2: 0\n    max_omega_radps: 180\n    max_slew_radps2: 600\n    enabled");
  expect_error(text, "thrusters[2].gain_n_per_radps2", line_of(text, "gain_n_per_radps2: 0"));
}

TEST(VehicleParams, StabilityAndRangesAreChecked) {
  std::string text = replaced(kVehicle, "cob_m: [0.0, 0.0, 0.0]", "cob_m: [0.0, 0.0, 0.1]");
  expect_error(text, "dynamics.cob_m", line_of(text, "cob_m"));

  text = replaced(kVehicle, "dt_s: 0.01", "dt_s: 0");
  expect_error(text, "dynamics.dt_s", line_of(text, "dt_s"));

  text = replaced(kVehicle, "water_density_kgm3: 1025", "water_density_kgm3: 10250");
  expect_error(text, "dynamics.water_density_kgm3", line_of(text, "water_density_kgm3"));

  text = replaced(kVehicle, "  dt_s: 0.01\n", "  dt_s: 0.01\n  current_E_mps: [0.5, 0.2]\n");
  expect_error(text, "dynamics.current_E_mps", line_of(text, "current_E_mps"));
}

TEST(VehicleModel, RejectsParametersThatNoFileCouldHold) {
  VehicleParams p = load(kVehicle);
  p.inertia_cg_kgm2(0, 0) = -10.0;  // -1 would be masked by m z_g^2 + K_pdot
  EXPECT_THROW(VehicleModel model(p), std::invalid_argument);
  p = load(kVehicle);
  const ThrusterParams extra = p.thrusters[0];
  p.thrusters.resize(kMaxThrusters + 1, extra);
  EXPECT_THROW(VehicleModel model(p), std::invalid_argument);
}

}  // namespace
}  // namespace devre::dynamics
