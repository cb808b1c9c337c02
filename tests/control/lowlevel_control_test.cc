// The low-level controller against the dynamics model of GARBI (no DDS): allocation, anti-windup,
// and the closed-loop depth and heading step responses with bounds derived below.

#include <gtest/gtest.h>

#include <cmath>

#include "dynamics/vehicle_model.h"
#include "dynamics/vehicle_params.h"
#include "lowlevel/controller.h"

namespace devre {
namespace {

using lowlevel_core::Allocator;
using lowlevel_core::Pid;
using Tau = Eigen::Matrix<double, 6, 1>;

dynamics::VehicleParams garbi() {
  return dynamics::load_vehicle_file(std::string(DEVRE_SOURCE_DIR) + "/scenarios/vehicles/garbi.yaml");
}

Allocator allocator_of(const dynamics::VehicleParams& p) {
  std::vector<lowlevel_core::Thruster> t;
  for (const auto& x : p.thrusters) t.push_back({x.name, x.position_G_m, x.direction_G, x.gain_n_per_radps2, x.max_omega_radps});
  return Allocator(t);
}

TEST(Allocation, ReproducesTheRequestedForceWhenUnsaturated) {
  const Allocator a = allocator_of(garbi());
  Tau tau;
  tau << 60.0, 0.0, -40.0, 0.0, 8.0, 12.0;  // surge, heave up, pitch and yaw moments
  const auto r = a.allocate(tau);
  EXPECT_FALSE(r.saturated);
  EXPECT_LT((a.force_of(r.omega_radps) - tau).norm(), 1e-9) << a.force_of(r.omega_radps).transpose();
  // omega = sign(u) sqrt(|u|): reverse thrust gives negative propeller speed.
  Tau back = Tau::Zero();
  back(0) = -50.0;
  const auto rb = a.allocate(back);
  EXPECT_LT(rb.omega_radps(0), 0.0);
  EXPECT_LT(rb.omega_radps(1), 0.0);
}

TEST(Allocation, SaturationKeepsTheDirectionAndTheVerticalAxis) {
  const Allocator a = allocator_of(garbi());
  Tau tau;
  tau << 600.0, 0.0, 100.0, 0.0, 0.0, 30.0;  // far more surge than the two horizontal thrusters give
  const auto r = a.allocate(tau);
  EXPECT_TRUE(r.saturated);
  const Tau got = a.force_of(r.omega_radps);
  // Surge and yaw scaled by the same factor: the direction of the horizontal demand is kept.
  EXPECT_NEAR(got(0) / got(5), tau(0) / tau(5), 1e-6);
  EXPECT_LT(got(0), tau(0));
  // Heave is delivered in full: horizontal saturation does not take from the vertical axis.
  EXPECT_NEAR(got(2), tau(2), 1e-9);
  for (Eigen::Index i = 0; i < r.omega_radps.size(); ++i) EXPECT_LE(std::abs(r.omega_radps(i)), 180.0 + 1e-9);
}

TEST(Pid, IntegralSeparationIgnoresLargeErrors) {
  Pid pid({1.0, 1.0, 0.0, 1e9, 10.0});
  pid.update(50.0, 0.0, 1.0);
  EXPECT_EQ(pid.integral(), 0.0);
  pid.update(5.0, 0.0, 1.0);
  EXPECT_EQ(pid.integral(), 5.0);
}

TEST(Pid, AntiWindupBoundsTheIntegral) {
  Pid pid({10.0, 2.0, 0.0, 50.0});
  for (int i = 0; i < 10000; ++i) pid.update(100.0, 0.0, 0.1);  // saturated for 1000 s
  EXPECT_LE(2.0 * pid.integral(), 50.0 + 1e-9);
  // After the error changes sign the output leaves saturation at once, not after unwinding.
  EXPECT_LT(pid.update(-1.0, 0.0, 0.1), 50.0);
}

// Closed loop: controller at 20 Hz on the true state, model at its dt.
struct Loop {
  dynamics::VehicleParams params = garbi();
  dynamics::VehicleModel model{params};
  Allocator alloc = allocator_of(params);
  dynamics::DynamicsState state;
  Pid depth{{200.0, 1.0, 0.0, alloc.axis_limits()(2)}};          // the paper's PI
  Pid heading{{3.0, 0.05, 2.5, alloc.axis_limits()(5), 10.0}};   // lowlevel's defaults
  Pid surge{{150.0, 20.0, 0.0, alloc.axis_limits()(0), 0.1}};     // lowlevel's defaults
  double depth_sp = 0.0, heading_sp_deg = 0.0;
  std::optional<double> surge_sp;

  void run(double seconds, const std::function<void(double t)>& observe) {
    const int per_control = static_cast<int>(std::lround(0.05 / params.dt_s));
    const int n = static_cast<int>(std::lround(seconds / 0.05));
    for (int k = 0; k < n; ++k) {
      const double z = state.eta(2), psi_deg = state.eta(5) * 180.0 / M_PI;
      const double w = state.nu(2), r_deg = state.nu(5) * 180.0 / M_PI;
      Tau tau = Tau::Zero();
      tau(2) = depth.update(depth_sp - z, w, 0.05);
      tau(5) = heading.update(std::remainder(heading_sp_deg - psi_deg, 360.0), r_deg, 0.05);
      if (surge_sp) {  // drag feed-forward plus PI, as lowlevel does
        const double u = *surge_sp;
        tau(0) = params.damping_linear(0) * u + params.damping_quadratic(0) * std::abs(u) * u +
                 surge.update(u - state.nu(0), 0.0, 0.05);
      }
      const auto omega = alloc.allocate(tau).omega_radps;
      dynamics::ThrusterVector cmd = dynamics::ThrusterVector::Zero();
      cmd.head(omega.size()) = omega;
      for (int i = 0; i < per_control; ++i) ASSERT_EQ(model.step(state, cmd, params.dt_s), dynamics::StepStatus::kOk);
      observe((k + 1) * 0.05);
    }
  }
};

// Depth step 1 -> 3 m with the paper's PI (P = 200 N/m, I = 1 N/(m s)).
// Bounds: the heave thrust saturates at 2 x 81 N; terminal heave speed v solves
// 66.1 v + 279.8 v^2 = 162, v = 0.65 m/s. Past the set point, the spring 200 N/m must absorb the
// kinetic energy of (m + Z_wdot) = 226.8 kg: 0.5 * 226.8 * 0.65^2 = 100 * os^2 gives os <= 0.69 m;
// drag only lowers it. The small-amplitude decay time of the linear damping is
// 2 * 226.8 / 66.1 = 6.9 s per e-fold: from 0.69 m to 0.2 m takes 8.5 s, so settling into
// +-0.2 m within 40 s of the step (the paper's figure, kept as the bound) holds with room.
TEST(DepthControl, StepResponseWithinTheDerivedBounds) {
  Loop loop;
  loop.state = loop.model.make_state((dynamics::Vector6d() << 0, 0, 1.0, 0, 0, 0).finished());
  loop.depth_sp = 1.0;
  loop.run(60.0, [](double) {});  // settle at 1 m first (the vehicle is 4.6 N buoyant)
  ASSERT_NEAR(loop.state.eta(2), 1.0, 0.05);
  loop.depth_sp = 3.0;
  double max_depth = 0.0, last_outside = 0.0;
  loop.run(80.0, [&](double t) {
    max_depth = std::max(max_depth, loop.state.eta(2));
    if (std::abs(loop.state.eta(2) - 3.0) > 0.2) last_outside = t;
  });
  const double overshoot = max_depth - 3.0;
  EXPECT_GT(overshoot, 0.0) << "a PI without D on this vehicle overshoots";
  EXPECT_LE(overshoot, 0.69);
  EXPECT_LE(last_outside, 40.0) << "settled into +-0.2 m at " << last_outside << " s";
  EXPECT_NEAR(loop.state.eta(2), 3.0, 0.05) << "the integral removes the buoyancy offset";
}

// Heading step 0 -> 90 deg with kp 3 N m/deg = 171.9 N m/rad, kd 2.5 N m s/deg = 143.2 N m s/rad
// (lowlevel defaults, docs/CONTROL.md), (Izz + N_rdot) = 29.1 kg m^2, yaw damping
// N_r + N_ur |u| = 0.72 hovering and 110.9 N m s/rad at 1.2 m/s:
//   wn = sqrt(171.9 / 29.1) = 2.43 rad/s; zeta = (143.2 + N_r(u)) / (2 sqrt(171.9 * 29.1)):
//   1.02 hovering, 1.80 at 1.2 m/s: never under-damped.
// Hovering: full differential thrust (48.6 N m) spins it at up to 76 deg/s; the PD brakes once
// kp e < kd r, i.e. from e = kd r / kp = 63 deg, and stopping from 76 deg/s against 48.6 N m
// takes 0.5 rad = 30 deg (drag only shortens it): no overshoot beyond 5 deg. Then the critically
// damped linear response brings 30 deg within 2 deg when (1 + wn t) e^(-wn t) < 1/15, wn t = 4.3,
// 1.8 s: with the spin-up, settled within 5 s.
// At 1.2 m/s: saturated at up to 27.5 deg/s (garbi.yaml) until kp e drops to 48.6 N m (e = 16 deg),
// 2.7 s; then the slow pole wn (zeta - sqrt(zeta^2 - 1)) = 0.74 rad/s brings 16 deg within 2 deg
// in ln(8) / 0.74 = 2.8 s: settled within 8 s; overdamped, so no overshoot beyond 2 deg.
void heading_step(double surge_mps, double overshoot_bound_deg, double settle_bound_s) {
  Loop loop;
  loop.state = loop.model.make_state((dynamics::Vector6d() << 0, 0, 3.0, 0, 0, 0).finished());
  loop.depth_sp = 3.0;
  if (surge_mps > 0) {
    loop.surge_sp = surge_mps;
    loop.run(30.0, [](double) {});  // up to speed, on heading 0
    ASSERT_NEAR(loop.state.nu(0), surge_mps, 0.02);
  }
  loop.heading_sp_deg = 90.0;
  double max_heading = 0.0, last_outside = 0.0;
  std::vector<double> tail;
  loop.run(40.0, [&](double t) {
    const double h = std::remainder(loop.state.eta(5) * 180.0 / M_PI, 360.0);
    max_heading = std::max(max_heading, h);
    if (std::abs(h - 90.0) > 2.0) last_outside = t;
    if (t > 20.0) tail.push_back(h);
  });
  EXPECT_LE(max_heading - 90.0, overshoot_bound_deg);
  EXPECT_LE(last_outside, settle_bound_s);
  // No limit cycle: after 20 s the error is small and only shrinks (the model loop has no noise;
  // the slow integral takes the last tenths of a degree out).
  for (std::size_t i = 0; i < tail.size(); ++i) {
    EXPECT_NEAR(tail[i], 90.0, 0.5);
    if (i > 0) {
      EXPECT_LE(std::abs(tail[i] - 90.0), std::abs(tail[i - 1] - 90.0) + 1e-9) << "at sample " << i;
    }
  }
}

TEST(HeadingControl, StepResponseHoveringWithinTheDerivedBounds) {
  heading_step(0.0, 5.0, 5.0);
}

TEST(HeadingControl, StepResponseAtSpeedWithinTheDerivedBounds) {
  heading_step(1.2, 2.0, 8.0);
}

}  // namespace
}  // namespace devre

namespace devre::lowlevel_core {
namespace {

// Who commands the thrusters, without DDS: each input's age against its timeout.
TEST(Arbiter, AFreshTeleopWithItsDeadmanHeldTakesOver) {
  ArbiterInputs in;
  in.teleop_age_ns = 100'000'000;
  in.deadman = true;
  in.nav_age_ns = 0;
  in.setpoint_age_ns = 0;
  EXPECT_EQ(arbitrate(in, {}).authority, Authority::kTeleop);
  in.deadman = false;
  const auto released = arbitrate(in, {});
  EXPECT_EQ(released.authority, Authority::kZero) << "a fresh teleop without deadman is not the loops either";
  EXPECT_EQ(released.why_zero, "teleop: deadman released");
}

TEST(Arbiter, AStaleTeleopGivesTheThrustersBackToTheLoops) {
  ArbiterInputs in;
  in.teleop_age_ns = 300'000'001;  // just past the 0.3 s timeout
  in.deadman = true;
  in.nav_age_ns = 10;
  in.setpoint_age_ns = 10;
  EXPECT_EQ(arbitrate(in, {}).authority, Authority::kAutomatic);
  in.teleop_only = true;  // unless the loops are not allowed to
  const auto d = arbitrate(in, {});
  EXPECT_EQ(d.authority, Authority::kZero);
  EXPECT_EQ(d.why_zero, "teleop: no fresh teleop sample (deadman)");
  in.teleop_age_ns.reset();
  EXPECT_EQ(arbitrate(in, {}).authority, Authority::kZero) << "teleop only, never a sample";
}

TEST(Arbiter, TheLoopsNeedFreshNavigationAndSetPoints) {
  ArbiterInputs in;
  ArbiterTimeouts t;
  EXPECT_EQ(arbitrate(in, t).why_zero, "no fresh nav/state") << "nothing yet";
  in.nav_age_ns = t.nav_ns;  // at the timeout: still fresh
  EXPECT_EQ(arbitrate(in, t).why_zero, "no fresh control/setpoint");
  in.setpoint_age_ns = t.setpoint_ns;
  EXPECT_EQ(arbitrate(in, t).authority, Authority::kAutomatic);
  in.nav_age_ns = t.nav_ns + 1;
  EXPECT_EQ(arbitrate(in, t).why_zero, "no fresh nav/state") << "navigation lost: zero, whatever the set point";
  in.nav_age_ns = 0;
  in.setpoint_age_ns = t.setpoint_ns + 1;
  EXPECT_EQ(arbitrate(in, t).why_zero, "no fresh control/setpoint");
}

}  // namespace
}  // namespace devre::lowlevel_core
