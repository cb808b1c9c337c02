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
  Pid heading{{3.0, 0.05, 6.0, alloc.axis_limits()(5), 10.0}};   // lowlevel's defaults
  double depth_sp = 0.0, heading_sp_deg = 0.0;

  void run(double seconds, const std::function<void(double t)>& observe) {
    const int per_control = static_cast<int>(std::lround(0.05 / params.dt_s));
    const int n = static_cast<int>(std::lround(seconds / 0.05));
    for (int k = 0; k < n; ++k) {
      const double z = state.eta(2), psi_deg = state.eta(5) * 180.0 / M_PI;
      const double w = state.nu(2), r_deg = state.nu(5) * 180.0 / M_PI;
      Tau tau = Tau::Zero();
      tau(2) = depth.update(depth_sp - z, w, 0.05);
      tau(5) = heading.update(std::remainder(heading_sp_deg - psi_deg, 360.0), r_deg, 0.05);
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
// 23 v + 279.8 v^2 = 162, v = 0.72 m/s. Past the set point, the spring 200 N/m must absorb the
// kinetic energy of (m + Z_wdot) = 226.8 kg: 0.5 * 226.8 * 0.72^2 = 100 * os^2 gives os <= 0.77 m;
// drag only lowers it. The small-amplitude decay time of the linear damping is
// 2 * 226.8 / 23 = 20 s per e-fold: settling into +-0.2 m within 40 s of the step.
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
  EXPECT_LE(overshoot, 0.77);
  EXPECT_LE(last_outside, 40.0) << "settled into +-0.2 m at " << last_outside << " s";
  EXPECT_NEAR(loop.state.eta(2), 3.0, 0.05) << "the integral removes the buoyancy offset";
}

// Heading step 0 -> 90 deg with kp 3 N m/deg, kd 6 N m s/deg (lowlevel defaults). Linear
// analysis with (Izz + N_rdot) = 29.1 kg m^2 and the hull's yaw damping N_r = 142 N m s/rad:
// wn = sqrt(171.9 / 29.1) = 2.43 rad/s, zeta = (343.8 + 142) / (2 sqrt(171.9 * 29.1)) = 3.4
// (overdamped): no overshoot beyond what the yaw-moment saturation (2 x 81 N x 0.3 m = 48.6 N m)
// adds, bounded here by 5 deg. The slow pole 2.43 (3.4 - sqrt(3.4^2 - 1)) = 0.36 rad/s needs
// ln(45) / 0.36 = 10.6 s to bring 90 deg within 2 deg: settled within 15 s.
TEST(HeadingControl, StepResponseWithinTheDerivedBounds) {
  Loop loop;
  loop.state = loop.model.make_state(dynamics::Vector6d::Zero());
  loop.heading_sp_deg = 90.0;
  double max_heading = 0.0, last_outside = 0.0;
  loop.run(40.0, [&](double t) {
    const double h = loop.state.eta(5) * 180.0 / M_PI;
    max_heading = std::max(max_heading, h);
    if (std::abs(h - 90.0) > 2.0) last_outside = t;
  });
  EXPECT_LE(max_heading - 90.0, 5.0);
  EXPECT_LE(last_outside, 15.0);
  EXPECT_NEAR(loop.state.eta(5) * 180.0 / M_PI, 90.0, 0.5);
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
