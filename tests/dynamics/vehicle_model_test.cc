// The vehicle model (eq. 1-5) against invariants and analytic solutions: equilibrium, passive
// roll/pitch stability, terminal speed, energy conservation, RK4 order, determinism, the pitch
// guard, water current, thruster geometry and input rejection.

#include "dynamics/vehicle_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "devre/units.h"
#include "dynamics/disturbance.h"
#include "dynamics/kinematics.h"
#include "dynamics/vehicle_params.h"
#include "garbi.h"

namespace devre::dynamics {
namespace {

constexpr double kDeg = kPi / 180.0;

// GARBI neutrally trimmed: buoyancy equal to weight (same expression, so bit-equal), CB directly
// above CG (as shipped).
VehicleParams trimmed() {
  VehicleParams p = garbi();
  p.buoyancy_n = p.weight_n();
  EXPECT_EQ(p.cob_G_m.head<2>(), p.cog_G_m.head<2>());
  EXPECT_LT(p.cob_G_m.z(), p.cog_G_m.z());
  return p;
}

Vector6d vec6(double a, double b, double c, double d, double e, double f) {
  Vector6d v;
  v << a, b, c, d, e, f;
  return v;
}

ThrusterVector command(std::initializer_list<double> omega) {
  ThrusterVector c = ThrusterVector::Zero();
  int i = 0;
  for (double w : omega) c(i++) = w;
  return c;
}

void run(const VehicleModel& model, DynamicsState& s, const ThrusterVector& cmd, double dt, long steps) {
  for (long i = 0; i < steps; ++i) ASSERT_EQ(model.step(s, cmd, dt), StepStatus::kOk) << "step " << i;
}

bool bitwise_equal(const DynamicsState& a, const DynamicsState& b) {
  return std::memcmp(a.eta.data(), b.eta.data(), sizeof(double) * 6) == 0 &&
         std::memcmp(a.nu.data(), b.nu.data(), sizeof(double) * 6) == 0 &&
         std::memcmp(a.eta_dot.data(), b.eta_dot.data(), sizeof(double) * 6) == 0 &&
         std::memcmp(a.nu_dot.data(), b.nu_dot.data(), sizeof(double) * 6) == 0 &&
         std::memcmp(a.tau.data(), b.tau.data(), sizeof(double) * 6) == 0 &&
         std::memcmp(a.omega_radps.data(), b.omega_radps.data(), sizeof(double) * kMaxThrusters) == 0 &&
         a.step == b.step && a.pitch_guard_steps == b.pitch_guard_steps &&
         a.saturated_steps == b.saturated_steps;
}

// ---------------------------------------------------------------------------------------------
// Structure of the matrices.

TEST(VehicleModel, ThrusterMatrixMatchesGarbiGeometry) {
  const VehicleModel model(garbi());
  ASSERT_EQ(model.thruster_count(), 4);
  // Column i = [direction; position x direction], by hand from garbi.yaml:
  //   port (-0.45, -0.30, 0) along x: moment (0, 0, +0.30)   (pushing the port side turns to starboard)
  //   starboard (-0.45, 0.30, 0) along x: (0, 0, -0.30)
  //   fore (0.45, 0, 0) along z (down): (0, -0.45, 0)        (pushing the bow down pitches nose down)
  //   aft (-0.45, 0, 0) along z: (0, +0.45, 0)
  ThrusterMatrix expected = ThrusterMatrix::Zero();
  expected.col(0) = vec6(1, 0, 0, 0, 0, 0.30);
  expected.col(1) = vec6(1, 0, 0, 0, 0, -0.30);
  expected.col(2) = vec6(0, 0, 1, 0, -0.45, 0);
  expected.col(3) = vec6(0, 0, 1, 0, 0.45, 0);
  EXPECT_LT((model.thruster_matrix() - expected).cwiseAbs().maxCoeff(), 1e-15);

  // k = 2.5e-3 N/(rad/s)^2. Differential +/-100 rad/s: +25 N and -25 N (reverse thrust has its
  // sign), no surge, yaw 0.30 * 25 + (-0.30) * (-25) = 15 N m.
  EXPECT_LT((model.tau(command({100, -100, 0, 0})) - vec6(0, 0, 0, 0, 0, 15.0)).norm(), 1e-12);
  // Both verticals at 120 rad/s: 2 * 36 = 72 N down, pitch moments cancel.
  EXPECT_LT((model.tau(command({0, 0, 120, 120})) - vec6(0, 0, 72.0, 0, 0, 0)).norm(), 1e-12);
  // Fore alone, reversed: 36 N up at the bow, nose up: pitch +0.45 * 36 = 16.2 N m.
  EXPECT_LT((model.tau(command({0, 0, -120, 0})) - vec6(0, 0, -36.0, 0, 16.2, 0)).norm(), 1e-12);
}

TEST(VehicleModel, MassMatrixIsFossensWithTheCgOffset) {
  const VehicleParams p = garbi();
  const VehicleModel model(p);
  const Matrix6d& m = model.mass_matrix();
  EXPECT_EQ(m, m.transpose());
  const double mass = 150.0, zg = 0.10;
  EXPECT_NEAR(m(0, 0), mass + 40.6, 1e-12);
  EXPECT_NEAR(m(2, 2), mass + 76.8, 1e-12);
  EXPECT_NEAR(m(0, 4), mass * zg, 1e-12);                      // surge-pitch: m z_g
  EXPECT_NEAR(m(1, 3), -mass * zg, 1e-12);                     // sway-roll: -m z_g
  EXPECT_NEAR(m(3, 3), 16.25 + mass * zg * zg + 0.24, 1e-12);  // parallel axes + added
  EXPECT_NEAR(m(4, 4), 31.25 + mass * zg * zg + 0.63, 1e-12);
  EXPECT_NEAR(m(5, 5), 27.25 + 1.84, 1e-12);
  EXPECT_LT((m * model.mass_matrix_inverse() - Matrix6d::Identity()).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(VehicleModel, CoriolisIsSkewSymmetricAndDoesNoWork) {
  const VehicleModel model(garbi());
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> speed(-2.0, 2.0);
  for (int i = 0; i < 1000; ++i) {
    const Vector6d nu = vec6(speed(rng), speed(rng), speed(rng), speed(rng), speed(rng), speed(rng));
    const Matrix6d c = model.coriolis_rigid_body(nu) + model.coriolis_added_mass(nu);
    EXPECT_EQ(c + c.transpose(), Matrix6d::Zero());  // exactly: the blocks are -S(a) and S(a)
    // nu^T C nu: a sum of products of size |nu|^2 |M| ~ 4 * 500; rounding ~ 1e-13 of that.
    const double scale = nu.squaredNorm() * model.mass_matrix().norm();
    EXPECT_LT(std::abs(nu.dot(c * nu)), 1e-14 * scale);
  }
}

TEST(VehicleModel, CoriolisForceInTheStepEqualsTheMatrixForm) {
  // With damping and restoring off, no thrust and no current, eq. 2 is nu_dot = -M^-1 C(nu) nu;
  // the step computes C nu from cross products, this compares it with the matrices.
  VehicleParams p = garbi();
  p.terms.damping = false;
  p.terms.restoring = false;
  const VehicleModel model(p);
  const Vector6d eta = vec6(1, 2, 3, 0.1, 0.2, 0.3);
  const Vector6d nu = vec6(0.5, -0.3, 0.2, 0.3, -0.2, 0.4);
  const Vector6d expected =
      -model.mass_matrix_inverse() * (model.coriolis_rigid_body(nu) + model.coriolis_added_mass(nu)) * nu;
  EXPECT_LT((model.acceleration(eta, nu, ThrusterVector::Zero()) - expected).norm(), 1e-14);
}

// The step evaluates eq. 2 in scalar code; this checks it against the exposed terms, all of them
// active (current included), at random states.
TEST(VehicleModel, EquationTwoIsAssembledFromTheExposedTerms) {
  VehicleParams p = garbi();
  p.current_E_mps = Eigen::Vector3d(0.3, -0.4, 0.1);
  const VehicleModel model(p);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const Vector6d eta = vec6(unit(rng), unit(rng), 10.0, unit(rng), 1.2 * unit(rng), 3.0 * unit(rng));
    const Vector6d nu = vec6(unit(rng), unit(rng), unit(rng), unit(rng), unit(rng), unit(rng));
    const ThrusterVector omega =
        command({180 * unit(rng), 180 * unit(rng), 180 * unit(rng), 180 * unit(rng)});
    const Vector6d nu_r = model.relative_velocity(eta, nu);
    const Eigen::Vector3d current_G = rotation_E_from_G(eta.tail<3>()).transpose() * p.current_E_mps;
    Vector6d frame = Vector6d::Zero();  // M_A times the rate of [R^T v_c; 0], -omega x v_c
    frame.head<3>() = p.added_mass.head<3>().cwiseProduct(-nu.tail<3>().cross(current_G));
    const Vector6d k = model.tau(omega) - model.coriolis_rigid_body(nu) * nu -
                       model.coriolis_added_mass(nu_r) * nu_r - model.damping(nu_r) * nu_r -
                       model.restoring(eta) + frame;
    const Vector6d expected = model.mass_matrix_inverse() * k;
    // Sums of terms up to ~1e3 N: rounding ~1e-13 of that, divided by masses ~100.
    EXPECT_LT((model.acceleration(eta, nu, omega) - expected).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(VehicleModel, RestoringForcesOfTheShippedVehicle) {
  const VehicleParams p = garbi();
  const VehicleModel model(p);
  const double net_n = p.buoyancy_n - p.weight_n();
  // Level and submerged (10 m): only the net buoyancy, upwards (-z); CB and CG on one vertical,
  // so no moment.
  EXPECT_LT((model.restoring(vec6(0, 0, 10, 0, 0, 0)) - vec6(0, 0, net_n, 0, 0, 0)).norm(), 1e-12);
  // Rolled 10 deg: the righting moment -W BG sin(phi) (about the origin, where the net buoyancy at
  // the CB adds nothing because the CB is the origin).
  const double w_bg = p.weight_n() * (p.cog_G_m.z() - p.cob_G_m.z());
  const Vector6d g = model.restoring(vec6(0, 0, 10, 10 * kDeg, 0, 0));
  EXPECT_NEAR(-g(3), -w_bg * std::sin(10 * kDeg), 1e-12);
  // At rest and level the heave row of M is decoupled: w_dot = -net / (m + Z_wdot).
  const Vector6d a = model.acceleration(vec6(0, 0, 10, 0, 0, 0), Vector6d::Zero(), ThrusterVector::Zero());
  EXPECT_NEAR(a(2), -net_n / (p.mass_kg + p.added_mass(2)), 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Physics over time.

TEST(VehicleModel, TrimmedVehicleAtRestStaysPut) {
  const VehicleModel model(trimmed());
  const Vector6d eta0 = vec6(10.0, -5.0, 20.0, 0.0, 0.0, 1.0);
  DynamicsState s = model.make_state(eta0);
  run(model, s, ThrusterVector::Zero(), 0.01, 6000);  // 60 s
  EXPECT_LT((s.eta.head<3>() - eta0.head<3>()).norm(), 1e-9);
  EXPECT_LT((s.eta.tail<3>() - eta0.tail<3>()).norm(), 1e-12);
  EXPECT_LT(s.nu.norm(), 1e-12);
}

// Released at 20 deg, the trimmed vehicle rights itself. Bound for the time: the roll (pitch)
// oscillator I phi'' + K_p phi' + W BG phi = 0 released from rest stays within
// phi0 e^(-zeta w_n t) / sqrt(1 - zeta^2), and the decay rate zeta w_n = K_p / (2 I) is smallest for
// the largest inertia I, which is the diagonal entry of M (about the origin, with added mass): the
// coupled sway motion can only lower the effective inertia, and the quadratic damping and the
// damped sway only take more energy out. So after t = ln(phi0 / (1 deg sqrt(1 - zeta^2))) / (zeta w_n)
// |angle| < 1 deg. Damped: the energy 1/2 nu^T M nu + W BG (1 - cos phi cos theta) never grows.
void expect_rights_itself(int axis) {
  const VehicleParams p = trimmed();
  const VehicleModel model(p);
  const double dt = p.dt_s;
  const double w_bg = p.weight_n() * (p.cog_G_m.z() - p.cob_G_m.z());
  const double inertia = model.mass_matrix()(axis, axis);
  const double k_lin = p.damping_linear(axis);
  const double zeta = k_lin / (2.0 * std::sqrt(w_bg * inertia));
  const double decay_per_s = k_lin / (2.0 * inertia);
  const double angle0 = 20 * kDeg, tolerance = 1 * kDeg;
  const double t_settle = std::log(angle0 / (tolerance * std::sqrt(1.0 - zeta * zeta))) / decay_per_s;
  const long steps = static_cast<long>(std::ceil(t_settle / dt));
  ASSERT_LT(zeta, 1.0);

  Vector6d eta0 = Vector6d::Zero();
  eta0(2) = 10.0;  // submerged: the water surface plays no part
  eta0(axis) = angle0;
  DynamicsState s = model.make_state(eta0);
  auto energy = [&](const DynamicsState& x) {
    return model.kinetic_energy(x.nu) + w_bg * (1.0 - std::cos(x.eta(3)) * std::cos(x.eta(4)));
  };
  const double e0 = energy(s);
  // RK4's local error is O((w_n dt)^5) relative: allow that much growth per step.
  const double w_n = std::sqrt(w_bg / inertia);
  const double slack = e0 * std::pow(w_n * dt, 5);
  double e = e0, max_growth = 0.0;
  int sign_changes = 0;
  for (long i = 0; i < steps; ++i) {
    const double before = s.eta(axis);
    ASSERT_EQ(model.step(s, ThrusterVector::Zero(), dt), StepStatus::kOk);
    const double now = energy(s);
    max_growth = std::max(max_growth, now - e);
    e = now;
    if ((before > 0) != (s.eta(axis) > 0)) ++sign_changes;
  }
  EXPECT_LE(max_growth, slack);
  EXPECT_LT(std::abs(s.eta(axis)), tolerance) << "after " << t_settle << " s";
  EXPECT_LT(e, 0.01 * e0);
  // An under-damped oscillation (zeta ~ 0.25), not a creep: it crosses level.
  EXPECT_GE(sign_changes, 1);
  // Other angle and heading stay level (the motion is symmetric).
  EXPECT_LT(std::abs(s.eta(axis == 3 ? 4 : 3)), 1e-9);
  EXPECT_LT(std::abs(s.eta(5)), 1e-9);
}

TEST(VehicleModel, ReleasedRolledItRightsItself) {
  expect_rights_itself(3);
}
TEST(VehicleModel, ReleasedPitchedItRightsItself) {
  expect_rights_itself(4);
}

TEST(VehicleModel, SurgeReachesTheAnalyticTerminalSpeed) {
  const VehicleParams p = trimmed();
  const VehicleModel model(p);
  const double omega = 150.0;  // below max_omega: no saturation
  const double thrust = 2.0 * p.thrusters[0].gain_n_per_radps2 * omega * omega;
  // X_u U + X_uu U^2 = T.
  const double xu = p.damping_linear(0), xuu = p.damping_quadratic(0);
  const double u_terminal = (-xu + std::sqrt(xu * xu + 4.0 * xuu * thrust)) / (2.0 * xuu);
  DynamicsState s = model.make_state(Vector6d::Zero());
  // The thrust line is at the CB, 0.10 m above the CG: the start pitches the nose down (~4 deg) and
  // stirs heave (w ~ 0.05 m/s). Surge settles with (m + X_udot) / (X_u + 2 X_uu U) = 1.1 s; the
  // slowest mode is heave, whose weak linear damping alone would give (m + Z_wdot) / Z_w = 9.9 s
  // (the pitch coupling makes it faster). 300 s is 30 of those: the transient is below
  // 0.05 e^-30 = 5e-15, and RK4 keeps the equilibrium exactly, so what is left is rounding.
  run(model, s, command({omega, omega, 0, 0}), p.dt_s, 30000);
  EXPECT_NEAR(s.nu(0), u_terminal, 0.01 * u_terminal);  // the requirement
  EXPECT_NEAR(s.nu(0), u_terminal, 1e-9 * u_terminal);  // what the analysis above predicts
  EXPECT_LT(s.nu.tail<5>().norm(), 1e-9);
  EXPECT_LT(std::abs(s.eta(4)), 1e-9);
  EXPECT_EQ(s.saturated_steps, 0u);
}

TEST(VehicleModel, ShippedVehicleCruisesAtThreeKnotsAndStaysNearlyLevel) {
  const VehicleParams p = garbi();
  const VehicleModel model(p);
  const double w_bg = p.weight_n() * (p.cog_G_m.z() - p.cob_G_m.z());
  const double munk_kg = p.added_mass(2) - p.added_mass(0);  // Z_wdot - X_udot (magnitudes)
  // Level flight at 3 knots is statically stable in pitch: the righting stiffness W BG exceeds the
  // Munk moment's (Z_wdot - X_udot) U^2 (garbi.yaml, choice of BG).
  EXPECT_GT(w_bg, munk_kg * 1.543 * 1.543);

  DynamicsState f = model.make_state(vec6(0, 0, 100, 0, 0, 0));  // rising ~28 m in 300 s
  run(model, f, command({180, 180, 0, 0}), p.dt_s, 30000);       // 300 s, see the surge test above
  // The damping was fitted to 1.543 m/s for the level, neutral vehicle; the shipped one rises
  // slowly (net buoyancy) and trims a little nose down, so its speed is within 1% of it.
  EXPECT_NEAR(f.nu(0), 1.543, 0.01 * 1.543);
  // The trim: the Munk moment of the rise (Z_wdot - X_udot) u w balances W BG sin(theta); the
  // other pitch terms vanish in steady flight (q = 0, the CB at the origin).
  EXPECT_LT(f.nu(2), 0.0);
  EXPECT_NEAR(std::sin(f.eta(4)), munk_kg * f.nu(0) * f.nu(2) / w_bg, 1e-9);
  EXPECT_LT(std::abs(f.eta(4)), 5 * kDeg);

  // Directionally stable at 3 knots: the linearised sway-yaw equations at speed U,
  //   (m + Y_vdot) v' = -Y_v(U) v - (m + X_udot) U r,  (Izz + N_rdot) r' = -(Y_vdot - X_udot) U v - N_r(U) r,
  // with Y_v(U) = Y_v + Y_uv U and N_r(U) = N_r + N_ur U (linear plus lift), are stable when
  // Y_v(U) N_r(U) > (m + X_udot)(Y_vdot - X_udot) U^2 (the Munk moment; garbi.yaml).
  const double u = f.nu(0);
  const double y_v = p.damping_linear(1) + p.damping_lift(1) * u, n_r = p.damping_linear(5) + p.damping_lift(5) * u;
  const double munk = (p.mass_kg + p.added_mass(0)) * (p.added_mass(1) - p.added_mass(0));
  EXPECT_GT(y_v * n_r, munk * u * u);
  // The lift alone keeps it stable at every speed: both sides grow as U^2.
  EXPECT_GT(p.damping_lift(1) * p.damping_lift(5), 3.0 * munk);
  // Their slowest eigenvalue is about -2 /s (and the quadratic damping only adds to it), so a yaw
  // kick of 0.5 rad/s has died out below 1e-9 after 30 s: e^(-2 * 30) ~ 1e-26.
  f.nu(5) = 0.5;
  run(model, f, command({180, 180, 0, 0}), p.dt_s, 3000);
  EXPECT_LT(std::abs(f.nu(5)), 1e-9);
  EXPECT_LT(std::abs(f.nu(1)), 1e-9);
  EXPECT_NEAR(f.nu(0), u, 1e-6);  // the cruise resumed
}

// The positive root of a x^2 + b x = c.
double balance(double a, double b, double c) {
  return (-b + std::sqrt(b * b + 4.0 * a * c)) / (2.0 * a);
}

// At full thrust each axis settles where the thrust equals linear plus quadratic drag from the
// vehicle file (lift needs surge speed: zero in sway, heave and a hovering turn). Transients die
// with time constants of at most (m + Y_vdot) / Y_v = 1.6 s (sway, the slowest; heave 1.4 s, yaw
// near its terminal rate (Izz + N_rdot) / (N_r + 2 N_rr r) = 0.4 s); 200 s is over 100 of them.
TEST(VehicleModel, TerminalSpeedsAtFullThrustBalanceLinearAndQuadraticDrag) {
  VehicleParams p = trimmed();
  ThrusterParams lateral = p.thrusters[0];  // the file's optional lateral thruster, fitted
  lateral.name = "lateral";
  lateral.position_G_m = p.cog_G_m;  // through the centre of gravity (garbi.yaml)
  lateral.direction_G = Eigen::Vector3d::UnitY();
  p.thrusters.push_back(lateral);
  const VehicleModel model(p);
  const double full = p.thrusters[0].max_omega_radps;
  const double f_max = p.thrusters[0].gain_n_per_radps2 * full * full;  // 81 N
  const long steps = static_cast<long>(200.0 / p.dt_s);
  struct Case {
    const char* axis;
    int index;
    ThrusterVector cmd;
    double force;
  };
  const double arm = std::abs(p.thrusters[0].position_G_m.y());  // 0.30 m
  for (const Case& c : {Case{"surge", 0, command({full, full, 0, 0, 0}), 2 * f_max},
                        Case{"sway", 1, command({0, 0, 0, 0, full}), f_max},
                        Case{"heave", 2, command({0, 0, full, full, 0}), 2 * f_max},
                        Case{"yaw, hovering", 5, command({full, -full, 0, 0, 0}), 2 * arm * f_max}}) {
    SCOPED_TRACE(c.axis);
    DynamicsState s = model.make_state(vec6(0, 0, 100, 0, 0, 0));
    run(model, s, c.cmd, p.dt_s, steps);
    const double expected = balance(p.damping_quadratic(c.index), p.damping_linear(c.index), c.force);
    EXPECT_NEAR(s.nu(c.index), expected, 1e-6);
    EXPECT_EQ(s.saturated_steps, 0u);
  }
}

// Lift damps sway, heave, pitch and yaw in proportion to the surge speed and is nothing at rest.
TEST(VehicleModel, LiftDampingGrowsWithSurgeSpeedAndVanishesAtRest) {
  const VehicleParams p = garbi();
  const VehicleModel model(p);
  Vector6d at_rest = vec6(0, 0.1, 0.1, 0.1, 0.1, 0.1);
  Vector6d moving = at_rest;
  moving(0) = 1.2;
  const Matrix6d d0 = model.damping(at_rest), d1 = model.damping(moving);
  for (int i = 1; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(d0(i, i), p.damping_linear(i) + p.damping_quadratic(i) * 0.1) << "axis " << i;
    EXPECT_DOUBLE_EQ(d1(i, i) - d0(i, i), p.damping_lift(i) * 1.2) << "axis " << i;
  }
  EXPECT_EQ(p.damping_lift(0), 0.0);
  EXPECT_GT(p.damping_lift(1), 0.0);
  EXPECT_GT(p.damping_lift(5), 0.0);
  // Backing up, the same lift opposes the cross flow.
  moving(0) = -1.2;
  EXPECT_DOUBLE_EQ(model.damping(moving)(5, 5), d1(5, 5));
  // At speed the yaw balance alone (no sideslip) gives a lower rate of full differential thrust
  // than hovering: 76.4 and 22.9 deg/s at 0 and 1.2 m/s (the sideslip's Munk moment raises the
  // latter again: TurningRatesAtSpeedAreTheCoupledSwayYawFigures).
  const double n_max = 2 * 0.30 * p.thrusters[0].gain_n_per_radps2 * 180 * 180;
  const double hover = balance(p.damping_quadratic(5), p.damping_linear(5), n_max);
  const double cruise = balance(p.damping_quadratic(5), p.damping_linear(5) + p.damping_lift(5) * 1.2, n_max);
  EXPECT_NEAR(hover / kDeg, 76.4, 0.5);
  EXPECT_NEAR(cruise / kDeg, 22.9, 0.5);
}

// Full differential thrust with the surge speed held by an added surge force: the full model
// against the coupled sway-yaw steady state that garbi.yaml derives its turning rates from,
//   sway  (Y_v + Y_uv U) v + Y_vv v|v| = -(m - X_udot) U r
//   yaw   (N_r + N_ur U) r + N_rr r^2  = N_thrust - (X_udot - Y_vdot) U v
// solved here by fixed-point iteration, and both against the file's figures (76.4, 27.5 and
// 22.8 deg/s). The full model adds the turn's heel, which the two equations leave out.
double coupled_turn_rate(const VehicleParams& p, double u, double n_thrust) {
  const double m = p.mass_kg, a_u = p.added_mass(0), a_v = p.added_mass(1);
  const double d_v = p.damping_linear(1) + p.damping_lift(1) * u, d_vv = p.damping_quadratic(1);
  const double d_r = p.damping_linear(5) + p.damping_lift(5) * u, d_rr = p.damping_quadratic(5);
  double r = 0.5;
  for (int i = 0; i < 200; ++i) {
    const double sway_force = (m + a_u) * u * r;  // the v < 0 that balances it: d_v |v| + d_vv v^2
    const double v = -(-d_v + std::sqrt(d_v * d_v + 4 * d_vv * sway_force)) / (2 * d_vv);
    const double munk = -(a_v - a_u) * u * v;  // > 0: helps the turn
    r = (-d_r + std::sqrt(d_r * d_r + 4 * d_rr * (n_thrust + munk))) / (2 * d_rr);
  }
  return r;
}

double full_model_turn_rate(const VehicleModel& model, double u_set) {
  const VehicleParams& p = model.params();
  DynamicsState s = model.make_state(vec6(0, 0, 50, 0, 0, 0), vec6(u_set, 0, 0, 0, 0, 0));
  const ThrusterVector turn = command({180, -180, 0, 0});  // port ahead, starboard astern
  double integral = 0.0;
  for (int i = 0; i < 4000; ++i) {  // 40 s: the sway and yaw time constants are ~0.3 s
    // The surge speed held by a PI on an added surge force (drag fed forward), as a cruise would.
    const double e = u_set - s.nu(0);
    integral += e * p.dt_s;
    const double drag = (p.damping_linear(0) + p.damping_quadratic(0) * std::abs(s.nu(0))) * s.nu(0);
    Vector6d push = Vector6d::Zero();
    push(0) = drag + 2000.0 * e + 5000.0 * integral;
    EXPECT_EQ(model.step(s, turn, p.dt_s, push), StepStatus::kOk);
  }
  EXPECT_NEAR(s.nu(0), u_set, 1e-4);
  EXPECT_NEAR(s.nu_dot(5), 0.0, 1e-6);  // steady
  return s.nu(5);
}

TEST(VehicleModel, TurningRatesAtSpeedAreTheCoupledSwayYawFigures) {
  const VehicleParams p = garbi();
  const VehicleModel model(p);
  const double n_thrust = 2 * 0.30 * p.thrusters[0].gain_n_per_radps2 * 180 * 180;  // 48.6 N m
  ASSERT_NEAR(n_thrust, 48.6, 1e-9);
  struct Case {
    double u_mps, file_deg_s;
  };
  for (const Case c : {Case{0.0, 76.4}, Case{1.2, 27.5}, Case{1.543, 22.8}}) {
    const double coupled = coupled_turn_rate(p, c.u_mps, n_thrust) / kDeg;
    const double full = full_model_turn_rate(model, c.u_mps) / kDeg;
    std::printf("U %.3f m/s: coupled sway-yaw %.2f deg/s, full model %.2f deg/s, file %.1f\n", c.u_mps, coupled,
                full, c.file_deg_s);
    EXPECT_NEAR(coupled, c.file_deg_s, 0.05) << "garbi.yaml's figure at " << c.u_mps << " m/s";
    // The turn's heel, which the two equations leave out, adds 0.02 deg/s.
    EXPECT_NEAR(full, coupled, 0.05) << "at " << c.u_mps << " m/s";
    EXPECT_NEAR(full, c.file_deg_s, 0.1) << "at " << c.u_mps << " m/s";
  }
}

TEST(VehicleModel, PositiveBuoyancyRisesAtTheAnalyticSpeed) {
  const VehicleParams p = garbi();
  const VehicleModel model(p);
  const double net = p.buoyancy_n - p.weight_n();
  const double zw = p.damping_linear(2), zww = p.damping_quadratic(2);
  const double w_terminal = (-zw + std::sqrt(zw * zw + 4.0 * zww * net)) / (2.0 * zww);
  // Time constant near the terminal speed (m + Z_wdot) / (Z_w + 2 Z_ww w) ~ 5 s; 150 s is 30 of them.
  // Start deep enough not to reach the surface.
  DynamicsState s = model.make_state(vec6(0, 0, 50, 0, 0, 0));
  run(model, s, ThrusterVector::Zero(), p.dt_s, 15000);
  EXPECT_NEAR(s.nu(2), -w_terminal, 1e-9);
  EXPECT_GT(s.eta(2), 0.0);
}

// The water surface: the buoyancy scales with the submerged fraction of the hull's height H, so
// the buoyant vehicle rises and floats where B f = W, its centre at z* = H W / B - H / 2 (0.447 m
// for GARBI: the top 3 mm out of the water), and settles there; pushed up with full vertical
// thrust it stays in the water too (the propellers lose their thrust as they leave it).
TEST(VehicleModel, ABuoyantVehicleFloatsAtItsWaterlineAndCannotLeaveTheWater) {
  const VehicleParams p = garbi();
  const VehicleModel model(p);
  const double h = p.dimensions_m.z();
  const double z_float = h * p.weight_n() / p.buoyancy_n - 0.5 * h;
  EXPECT_NEAR(model.submerged_fraction(10.0), 1.0, 0.0);
  EXPECT_NEAR(model.submerged_fraction(0.0), 0.5, 1e-15);
  EXPECT_NEAR(model.submerged_fraction(-h), 0.0, 0.0);
  DynamicsState s = model.make_state(vec6(0, 0, 5, 0, 0, 0));
  double highest = 1e9;
  for (int i = 0; i < 30000; ++i) {  // 300 s: the rise (5 m at 0.056 m/s) and the settling
    ASSERT_EQ(model.step(s, ThrusterVector::Zero(), p.dt_s), StepStatus::kOk);
    highest = std::min(highest, s.eta(2));
  }
  std::printf("floats at %.4f m (analytic %.4f m), highest %.4f m\n", s.eta(2), z_float, highest);
  EXPECT_NEAR(s.eta(2), z_float, 1e-3);
  EXPECT_NEAR(s.nu(2), 0.0, 1e-4);
  // It arrives at the rise speed w into the waterline's spring k = B / H (1640 N/m) on the heave
  // mass m + Z_wdot (227 kg), lightly damped: it overshoots by at most w / w_n = w sqrt(m / k),
  // 2.1 cm, and stays in the water.
  const double k = p.buoyancy_n / h, m = p.mass_kg + p.added_mass(2);
  const double w_rise = 0.056;  // vehicle file: Z_w w + Z_ww w^2 = B - W
  EXPECT_GT(highest, z_float - w_rise * std::sqrt(m / k) - 1e-3);
  // Full up-thrust on the vertical thrusters: still in the water (more than half submerged).
  ThrusterVector up = ThrusterVector::Zero();
  for (int i = 0; i < model.thruster_count(); ++i) {
    if (std::abs(p.thrusters[static_cast<std::size_t>(i)].direction_G.z()) > 0.5) {
      up(i) = -std::copysign(p.thrusters[static_cast<std::size_t>(i)].max_omega_radps,
                             p.thrusters[static_cast<std::size_t>(i)].direction_G.z());
    }
  }
  for (int i = 0; i < 6000; ++i) {
    ASSERT_EQ(model.step(s, up, p.dt_s), StepStatus::kOk);
    highest = std::min(highest, s.eta(2));
  }
  std::printf("with full up-thrust: %.4f m (highest %.4f m)\n", s.eta(2), highest);
  EXPECT_LT(s.eta(2), z_float);  // pushed up a little
  EXPECT_GT(highest, 0.0);       // its centre never out of the water
}

TEST(VehicleModel, KineticEnergyIsConservedWithoutDampingAndRestoring) {
  VehicleParams p = garbi();
  p.terms.damping = false;
  p.terms.restoring = false;
  const VehicleModel model(p);
  DynamicsState s = model.make_state(Vector6d::Zero(), vec6(0.5, -0.3, 0.2, 0.3, -0.2, 0.4));
  const double e0 = model.kinetic_energy(s.nu);
  // d/dt (1/2 nu^T M nu) = -nu^T C(nu) nu = 0. RK4 at rates ~0.5 rad/s and dt = 0.01 s errs by
  // ~(0.005)^5 per step relative, ~3e-8 over 10^4 steps, well inside 1e-6.
  double worst = 0.0;
  for (int i = 0; i < 10000; ++i) {  // 100 s
    ASSERT_EQ(model.step(s, ThrusterVector::Zero(), p.dt_s), StepStatus::kOk);
    worst = std::max(worst, std::abs(model.kinetic_energy(s.nu) - e0) / e0);
  }
  EXPECT_LT(worst, 1e-6);
  // The motion is not trivial: the velocity has turned.
  EXPECT_GT((s.nu - vec6(0.5, -0.3, 0.2, 0.3, -0.2, 0.4)).norm(), 0.1);
}

// RK4's global error is C dt^4: halving dt divides it by 16. Against a reference at dt / 16 (error
// 16^4 = 65536 times smaller than at dt), the ratio of the errors at 2 dt and dt is ~16. The
// quadratic damping is switched off because nu |nu| is only once differentiable where a velocity
// crosses zero, which costs RK4 its order there; this checks the integrator on a smooth field.
TEST(VehicleModel, Rk4ConvergesAtFourthOrder) {
  VehicleParams p = garbi();
  p.damping_quadratic.setZero();
  const VehicleModel model(p);
  const Vector6d eta0 = vec6(0, 0, 5, 0.3, -0.2, 0.5);
  const Vector6d nu0 = vec6(0.3, 0.1, -0.1, 0.2, -0.1, 0.15);
  const ThrusterVector cmd = command({120, 80, 60, -40});
  auto simulate = [&](double dt, long steps) {
    DynamicsState s = model.make_state(eta0, nu0);
    s.omega_radps = cmd;  // propellers already at speed: the input is constant, no slew
    run(model, s, cmd, dt, steps);
    Vector12d x;
    x << s.eta, s.nu;
    return x;
  };
  // dt = 0.02 and 0.01 s: |lambda| dt <= 0.08 for the fastest mode (sway, 3.7 /s), asymptotic.
  const double t_end = 10.0;
  const auto reference = simulate(0.000625, 16000);
  const double e_coarse = (simulate(0.02, 500) - reference).cwiseAbs().maxCoeff();
  const double e_fine = (simulate(0.01, 1000) - reference).cwiseAbs().maxCoeff();
  const double ratio = e_coarse / e_fine;
  EXPECT_GE(ratio, 12.0) << "e(0.02) = " << e_coarse << ", e(0.01) = " << e_fine << " at t = " << t_end;
  EXPECT_LE(ratio, 20.0) << "e(0.02) = " << e_coarse << ", e(0.01) = " << e_fine;
  // The errors are truncation, far above rounding (~1e-15 of states of size ~10) and the
  // reference's own error (e_fine / 65536).
  EXPECT_GT(e_fine, 1e-11);
}

TEST(VehicleModel, TwoRunsAreBitIdentical) {
  const VehicleModel a(garbi()), b(garbi());
  DynamicsState sa = a.make_state(vec6(0, 0, 10, 0.1, 0.0, 0.5)),
                sb = b.make_state(vec6(0, 0, 10, 0.1, 0.0, 0.5));
  for (int i = 0; i < 3000; ++i) {
    const double t = 0.01 * i;
    const ThrusterVector cmd =
        command({150 * std::sin(0.3 * t), 170 * std::cos(0.2 * t), 100 * std::sin(0.7 * t), -90.0});
    ASSERT_EQ(a.step(sa, cmd, 0.01), StepStatus::kOk);
    ASSERT_EQ(b.step(sb, cmd, 0.01), StepStatus::kOk);
  }
  EXPECT_TRUE(bitwise_equal(sa, sb));
  EXPECT_GT(sa.nu.norm(), 0.1);
}

TEST(VehicleModel, NuDotIsTheAccelerationAtTheNewState) {
  const VehicleModel model(garbi());
  DynamicsState s = model.make_state(vec6(0, 0, 10, 0.1, -0.1, 0.5), vec6(0.5, 0, 0, 0, 0, 0.1));
  const ThrusterVector cmd = command({150, 120, 30, -30});
  run(model, s, cmd, 0.01, 50);
  EXPECT_EQ(s.nu_dot, model.acceleration(s.eta, s.nu, s.omega_radps));
  EXPECT_EQ(s.tau, model.tau(s.omega_radps));
  EXPECT_EQ(s.eta_dot, pose_rate(s.eta, s.nu));  // the same code path
}

// The first RK4 stage comes from the previous step's final evaluation. With a constant command it is
// the same evaluation, bit for bit; with a changing one it is corrected by M^-1 (tau' - tau) (eq. 2
// is affine in tau), which differs from a fresh evaluation by rounding only.
TEST(VehicleModel, ReusedFirstStageEqualsAFreshEvaluation) {
  const VehicleModel model(garbi());
  const DynamicsState start = model.make_state(vec6(0, 0, 10, 0.1, -0.1, 0.5), vec6(0.5, 0, 0, 0, 0, 0.1));
  auto run_pair = [&](bool varying) {
    DynamicsState reused = start, fresh = start;
    for (int i = 0; i < 2000; ++i) {
      const ThrusterVector cmd =
          varying ? command({150 * std::sin(0.01 * i), 120.0, 60 * std::cos(0.02 * i), -30.0})
                  : command({150, 120, 60, -30});
      fresh.rates.model_id = 0;  // forget the cached rates: k1 is evaluated afresh
      EXPECT_EQ(model.step(reused, cmd, 0.01), StepStatus::kOk);
      EXPECT_EQ(model.step(fresh, cmd, 0.01), StepStatus::kOk);
    }
    return std::make_pair(reused, fresh);
  };
  const auto [a, b] = run_pair(false);
  // Not bitwise overall: the slewing propellers change tau during the first 0.25 s.
  EXPECT_LT((a.nu - b.nu).cwiseAbs().maxCoeff(), 1e-12);
  const auto [c, d] = run_pair(true);
  // Rounding of ~1e-16 per step in a damped system: far below 1e-12 after 2000 steps.
  EXPECT_LT((c.nu - d.nu).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((c.eta - d.eta).cwiseAbs().maxCoeff(), 1e-12);

  // Constant tau: bitwise. Propellers already at the command, so tau never changes.
  DynamicsState e = start, f = start;
  const ThrusterVector cmd = command({150, 120, 60, -30});
  e.omega_radps = f.omega_radps = cmd;
  ASSERT_EQ(model.step(e, cmd, 0.01), StepStatus::kOk);  // first step: the cache still has tau = 0
  f = e;
  for (int i = 0; i < 500; ++i) {
    f.rates.model_id = 0;
    ASSERT_EQ(model.step(e, cmd, 0.01), StepStatus::kOk);
    ASSERT_EQ(model.step(f, cmd, 0.01), StepStatus::kOk);
  }
  EXPECT_EQ(std::memcmp(e.nu.data(), f.nu.data(), sizeof(double) * 6), 0);
  EXPECT_EQ(std::memcmp(e.eta.data(), f.eta.data(), sizeof(double) * 6), 0);
}

// At the surface the submerged fraction f < 1 scales thrust and the sea's force (derivative()),
// so the reused first stage's correction for a new tau must be scaled by f as well. Before that
// factor, a floating vehicle with a changing thrust parted from the fresh evaluation by ~1e-4 m
// within seconds (the integrator fell to first order whenever tau changed).
TEST(VehicleModel, ReusedFirstStageEqualsAFreshEvaluationAtTheSurface) {
  const VehicleParams p = garbi();
  const VehicleModel model(p);
  const double h = p.dimensions_m.z();
  const double z_float = h * p.weight_n() / p.buoyancy_n - 0.5 * h;
  const DynamicsState start = model.make_state(vec6(0, 0, z_float, 0, 0, 0));
  ASSERT_LT(model.submerged_fraction(z_float), 1.0);  // floating: its top at the surface

  // Thrust ramping: the vertical pair pushing up (lifting the hull further out, to f ~ 0.89 at
  // full up-thrust) and the horizontal pair speeding up and turning, so that thrust changes at
  // every step while the vehicle stays at the surface (f < 1 throughout).
  DynamicsState reused = start, fresh = start;
  double f_max = 0.0, f_min = 1.0;
  for (int i = 0; i < 1000; ++i) {
    const double t = 0.01 * i;
    const double up = -180.0 * std::min(1.0, t / 3.0);  // + pushes down (garbi.yaml)
    const ThrusterVector cmd = command({20.0 * t, 15.0 * t, up, up});
    fresh.rates.model_id = 0;  // forget the cached rates: k1 evaluated afresh
    ASSERT_EQ(model.step(reused, cmd, 0.01), StepStatus::kOk);
    ASSERT_EQ(model.step(fresh, cmd, 0.01), StepStatus::kOk);
    f_max = std::max(f_max, model.submerged_fraction(reused.eta(2)));
    f_min = std::min(f_min, model.submerged_fraction(reused.eta(2)));
  }
  std::printf("thrust ramping at the surface: f in [%.3f, %.3f]\n", f_min, f_max);
  EXPECT_LT(f_max, 1.0) << "the vehicle left the surface: the case is not tested";
  EXPECT_LT(f_min, 0.92);        // well out of the water
  EXPECT_GT(reused.nu(0), 0.5);  // and under way
  EXPECT_LT((reused.nu - fresh.nu).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((reused.eta - fresh.eta).cwiseAbs().maxCoeff(), 1e-12);

  // The sea's force changing at every step (a Disturbance), the vertical pair holding the hull
  // up at full thrust (constant, so only the sea's part of tau changes).
  Disturbance sea_a(DisturbanceParams{vec6(30, 30, 20, 5, 5, 5), 2.0}, 7);
  Disturbance sea_b(DisturbanceParams{vec6(30, 30, 20, 5, 5, 5), 2.0}, 7);
  const ThrusterVector hold_up = command({0, 0, -180, -180});
  reused = start;
  fresh = start;
  reused.omega_radps = fresh.omega_radps = hold_up;  // no slew: the thrust is constant
  f_max = 0.0;
  f_min = 1.0;
  for (int i = 0; i < 1000; ++i) {
    const Vector6d force_a = sea_a.advance(0.01), force_b = sea_b.advance(0.01);
    fresh.rates.model_id = 0;
    ASSERT_EQ(model.step(reused, hold_up, 0.01, force_a), StepStatus::kOk);
    ASSERT_EQ(model.step(fresh, hold_up, 0.01, force_b), StepStatus::kOk);
    f_max = std::max(f_max, model.submerged_fraction(reused.eta(2)));
    f_min = std::min(f_min, model.submerged_fraction(reused.eta(2)));
  }
  std::printf("the sea at the surface: f in [%.3f, %.3f]\n", f_min, f_max);
  EXPECT_LT(f_max, 1.0);
  EXPECT_LT(f_min, 0.92);
  EXPECT_GT(reused.eta.head<2>().norm(), 1e-3);  // the sea did move it
  EXPECT_LT((reused.nu - fresh.nu).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((reused.eta - fresh.eta).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(VehicleModel, EditingTheStateInvalidatesTheCachedRates) {
  const VehicleModel model(garbi());
  DynamicsState s = model.make_state(vec6(0, 0, 10, 0.1, -0.1, 0.5), vec6(0.5, 0, 0, 0, 0, 0.1));
  run(model, s, command({150, 120, 60, -30}), 0.01, 10);
  s.eta(3) += 0.3;  // a caller re-poses the vehicle: rolled further
  DynamicsState forgot = s;
  forgot.rates.model_id = 0;
  ASSERT_EQ(model.step(s, command({150, 120, 60, -30}), 0.01), StepStatus::kOk);
  ASSERT_EQ(model.step(forgot, command({150, 120, 60, -30}), 0.01), StepStatus::kOk);
  EXPECT_TRUE(bitwise_equal(s, forgot));
  // Another model (even with the same parameters) never uses this model's cache.
  const VehicleModel other(garbi());
  DynamicsState t = s;
  forgot = s;
  forgot.rates.model_id = 0;
  ASSERT_EQ(other.step(t, command({150, 120, 60, -30}), 0.01), StepStatus::kOk);
  ASSERT_EQ(other.step(forgot, command({150, 120, 60, -30}), 0.01), StepStatus::kOk);
  EXPECT_TRUE(bitwise_equal(t, forgot));
}

// ---------------------------------------------------------------------------------------------
// Pitch singularity.

TEST(VehicleModel, PurePitchLoopsThroughThePoleWithTheRightAttitude) {
  // A body with its CG at the origin spinning about a principal axis keeps its rate (Euler's
  // equations, omega x I omega = 0); with phi = 0 the guard multiplies zeros, so the attitude after
  // passing 90 deg must be exactly Ry(theta0 + q t), now written as (pi, pi - theta, pi).
  VehicleParams p = garbi();
  p.cog_G_m.setZero();
  p.cob_G_m.setZero();
  p.terms.damping = false;
  p.terms.restoring = false;
  const VehicleModel model(p);
  const double theta0 = 0.5 * kPi - 3e-4, q = 0.5;  // starts inside the guard band
  DynamicsState s = model.make_state(vec6(0, 0, 10, 0, theta0, 0), vec6(0, 0, 0, 0, q, 0));
  run(model, s, ThrusterVector::Zero(), 0.01, 100);
  EXPECT_GE(s.pitch_guard_steps, 1u);
  EXPECT_NEAR(std::abs(s.eta(3)), kPi, 1e-9);  // flipped representation (pi, pi - theta, pi)
  EXPECT_NEAR(std::abs(s.eta(5)), kPi, 1e-9);
  const Eigen::Matrix3d expected = rotation_E_from_G({0.0, theta0 + q * 1.0, 0.0});
  EXPECT_LT((rotation_E_from_G(s.eta.tail<3>()) - expected).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(s.nu(4), q, 1e-15);
}

TEST(VehicleModel, TumblingThroughThePoleStaysFiniteAndIsCounted) {
  VehicleParams p = garbi();
  p.terms.damping = false;
  p.terms.restoring = false;
  const VehicleModel model(p);
  // Roll and yaw rates as well: at the pole T^-1 would divide by cos(theta) = 0.
  const Vector6d nu0 = vec6(0.2, 0, 0, 0.3, 0.8, 0.2);
  DynamicsState s = model.make_state(vec6(0, 0, 10, 0.2, 0.5 * kPi - 2e-4, 0.1), nu0);
  // Without restoring forces and current, nu never depends on eta: a run elsewhere must give the
  // same velocities bit for bit, so the guard cannot leak into the dynamics.
  DynamicsState level = model.make_state(vec6(0, 0, 10, 0, 0, 0), nu0);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(model.step(s, ThrusterVector::Zero(), 0.01), StepStatus::kOk) << i;
    ASSERT_EQ(model.step(level, ThrusterVector::Zero(), 0.01), StepStatus::kOk);
    ASSERT_TRUE(s.eta.allFinite());
    ASSERT_LE(std::abs(s.eta(4)), 0.5 * kPi);
  }
  EXPECT_GE(s.pitch_guard_steps, 1u);
  EXPECT_EQ(std::memcmp(s.nu.data(), level.nu.data(), sizeof(double) * 6), 0);
}

// ---------------------------------------------------------------------------------------------
// Water current.

TEST(VehicleModel, DriftingWithTheWaterFeelsNoForce) {
  VehicleParams p = trimmed();
  p.current_E_mps = Eigen::Vector3d(0.3, -0.2, 0.05);
  const VehicleModel model(p);
  const Vector6d eta0 = vec6(0, 0, 20, 0, 0, 0.7);
  Vector6d nu0 = Vector6d::Zero();
  nu0.head<3>() = rotation_E_from_G(eta0.tail<3>()).transpose() * p.current_E_mps;
  EXPECT_LT(model.relative_velocity(eta0, nu0).norm(), 1e-16);
  EXPECT_LT(model.acceleration(eta0, nu0, ThrusterVector::Zero()).norm(), 1e-13);
  DynamicsState s = model.make_state(eta0, nu0);
  run(model, s, ThrusterVector::Zero(), 0.01, 1000);
  EXPECT_LT((s.eta.head<3>() - eta0.head<3>() - 10.0 * p.current_E_mps).norm(), 1e-9);
}

// Galilean invariance: in a uniform current, the motion relative to the water is the motion in still
// water. Both runs are RK4 at the same dt, so they differ only by their truncation errors, which
// are ~1e-10 over this run (compare the RK4 order test: 1e-7 at dt = 0.02, so /16 at 0.01 and
// most of it common to both runs); 1e-8 leaves a margin.
TEST(VehicleModel, MotionRelativeToTheWaterIsTheStillWaterMotion) {
  VehicleParams still_p = garbi();
  VehicleParams moving_p = still_p;
  moving_p.current_E_mps = Eigen::Vector3d(0.4, 0.3, 0.0);
  const VehicleModel still(still_p), moving(moving_p);
  const Vector6d eta0 = vec6(0, 0, 20, 0.1, -0.05, 0.3);
  const Vector6d nu_r0 = vec6(0.5, 0.1, 0.0, 0.1, 0.05, 0.2);
  Vector6d nu0 = nu_r0;
  nu0.head<3>() += rotation_E_from_G(eta0.tail<3>()).transpose() * moving_p.current_E_mps;
  DynamicsState a = still.make_state(eta0, nu_r0), b = moving.make_state(eta0, nu0);
  const ThrusterVector cmd = command({150, 100, 40, -20});
  const double t = 20.0;
  run(still, a, cmd, 0.01, 2000);
  run(moving, b, cmd, 0.01, 2000);
  EXPECT_LT((moving.relative_velocity(b.eta, b.nu) - a.nu).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((b.eta.tail<3>() - a.eta.tail<3>()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((b.eta.head<3>() - a.eta.head<3>() - t * moving_p.current_E_mps).cwiseAbs().maxCoeff(), 1e-8);
}

// ---------------------------------------------------------------------------------------------
// Propellers and input rejection.

TEST(VehicleModel, CommandsAreLimitedAndSlewed) {
  const VehicleParams p = garbi();
  const VehicleModel model(p);
  DynamicsState s = model.make_state(vec6(0, 0, 10, 0, 0, 0));
  const ThrusterVector cmd = command({1000, -1000, 90, 0});
  ASSERT_EQ(model.step(s, cmd, 0.01), StepStatus::kOk);
  // 600 rad/s^2 * 0.01 s = 6 rad/s per step.
  EXPECT_EQ(s.omega_radps(0), 6.0);
  EXPECT_EQ(s.omega_radps(1), -6.0);
  EXPECT_EQ(s.saturated_steps, 1u);
  run(model, s, cmd, 0.01, 49);  // 0.5 s: 180 / 600 = 0.3 s to full speed
  EXPECT_EQ(s.omega_radps(0), 180.0);
  EXPECT_EQ(s.omega_radps(1), -180.0);
  EXPECT_EQ(s.omega_radps(2), 90.0);
  EXPECT_EQ(s.saturated_steps, 50u);
}

TEST(VehicleModel, NonFiniteInputIsNeverIntegrated) {
  const VehicleModel model(garbi());
  DynamicsState s = model.make_state(vec6(1, 2, 10, 0.1, 0.1, 0.3), vec6(0.5, 0, 0, 0, 0, 0.1));
  run(model, s, command({100, 100, 0, 0}), 0.01, 10);
  const DynamicsState before = s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const ThrusterVector& bad :
       {command({nan, 100, 0, 0}), command({100, 100, 0, inf}), command({100, -inf, 0, 0})}) {
    EXPECT_FALSE(model.valid_command(bad));
    EXPECT_EQ(model.step(s, bad, 0.01), StepStatus::kNonFiniteCommand);
    EXPECT_TRUE(bitwise_equal(s, before));
  }
  for (double dt : {0.0, -0.01, nan, inf}) {
    EXPECT_EQ(model.step(s, command({100, 100, 0, 0}), dt), StepStatus::kInvalidTimeStep);
    EXPECT_TRUE(bitwise_equal(s, before));
  }
  // Entries beyond the vehicle's 4 thrusters are not commands.
  ThrusterVector padded = command({100, 100, 0, 0});
  padded(6) = nan;
  EXPECT_TRUE(model.valid_command(padded));
  EXPECT_EQ(model.step(s, padded, 0.01), StepStatus::kOk);
  EXPECT_EQ(s.omega_radps(6), 0.0);
}

TEST(VehicleModel, DivergedResultIsNotCommitted) {
  // A state already at 1e200 m/s overflows to inf in the quadratic damping: rejected, not stored.
  const VehicleModel model(garbi());
  DynamicsState s = model.make_state(Vector6d::Zero());
  s.nu(0) = 1e200;
  const DynamicsState before = s;
  EXPECT_EQ(model.step(s, ThrusterVector::Zero(), 0.01), StepStatus::kNonFiniteResult);
  EXPECT_TRUE(bitwise_equal(s, before));
  EXPECT_STREQ(to_string(StepStatus::kNonFiniteResult), "integration result not finite");
}

}  // namespace
}  // namespace devre::dynamics
