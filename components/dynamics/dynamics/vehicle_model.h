#pragma once
// VehicleModel: the 6-DOF vehicle dynamics of the paper (section 3.2.1, eq. 1-5) in Fossen's form,
//
//   eq. 1  B u = M nu_dot + C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta)
//   eq. 2  nu_dot = M^-1 (B u - C nu - D nu - g)         M = M_RB + M_A, inverse precomputed
//   eq. 4  eta_dot = [R(Theta) nu1; T(Theta)^-1 nu2]
//   eq. 3, 5  (eta, nu) integrated together by fixed-step RK4
//
// with u_i = omega_i |omega_i| (signed, so that reverse thrust works) and each thruster's gain in B.
// Water current (constant in {E}): the hydrodynamic terms use nu_r = nu - [R^T v_c; 0]; the added
// mass also accelerates with the current as seen from the rotating body (the M_A term in
// acceleration()), which makes the model Galilean invariant: a vehicle drifting with the water feels
// no force.
//
// Reads:  ThrusterVector of commanded propeller speeds omega_cmd_radps (first n entries, rad/s, in
//         the order of params().thrusters).
// Writes: DynamicsState: eta and eta_dot in {E} (m, rad; m/s, rad/s), nu and nu_dot in {G} (m/s,
//         rad/s; m/s^2, rad/s^2), the propeller speeds and generalised thrust of the step, counters.
//         Angles are kept in theta in [-pi/2, pi/2], phi and psi in [-pi, pi) (normalize_pose).
// Rate:   one step() per dt_s (params().dt_s from the vehicle file, or the caller's).
//
// D(nu_r) is diagonal: linear, quadratic (|nu_r,i|) and lift (|u_r|: the hull's cross-flow lift,
// which damps sway, heave, pitch and yaw in proportion to the surge speed and vanishes at rest).
//
// The water surface at z = 0 (ModelTerms::surface): the submerged fraction of the hull's height,
// f = clamp((z + H/2) / H, 0, 1), scales the buoyancy and the thrust; the vehicle floats where
// B f = W (GARBI: its centre 0.447 m deep, the top at the surface). Waves, the centre of buoyancy's
// shift and the added mass' change at the surface are not modelled.
// Not modelled here: contact with the terrain (the dynamics component's, from the world), thruster-hull
// interaction, cross-coupled damping.
//
// Propellers: the command is limited to +/-max_omega_radps (counted in saturated_steps) and the
// propeller speed follows it at most max_slew_radps2; the resulting speed is held over the step.
//
// A step never allocates (fixed-size Eigen types only) and never throws. A non-finite command or
// time step is rejected before anything is integrated, and a step whose result is not finite is
// not committed: in both cases the state is left unchanged and the status says why, so that the
// caller counts and reports it (the model keeps no error counters, the state stays as it was).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "dynamics/vehicle_params.h"

namespace devre::dynamics {

using Vector12d = Eigen::Matrix<double, 12, 1>;

struct DynamicsState {
  Vector6d eta = Vector6d::Zero();      // {E}: x, y, z (m, NED), phi, theta, psi (rad, ZYX)
  Vector6d nu = Vector6d::Zero();       // {G}: u, v, w (m/s), p, q, r (rad/s)
  Vector6d eta_dot = Vector6d::Zero();  // eq. 4 at (eta, nu): {E} velocity (m/s), Euler rates (rad/s)
  Vector6d nu_dot = Vector6d::Zero();   // eq. 2 at (eta, nu) with tau: the paper's (a, alpha) in {G}
  Vector6d tau = Vector6d::Zero();      // {G}: B u of the last step (N, N m)
  ThrusterVector omega_radps = ThrusterVector::Zero();  // propeller speeds of the last step (rad/s)
  std::uint64_t step = 0;                               // committed steps
  std::uint64_t pitch_guard_steps = 0;                  // steps in which T^-1 used the |cos(theta)| floor
  std::uint64_t saturated_steps = 0;                    // steps in which a command exceeded max_omega_radps

  // step()'s bookkeeping, not for callers: eq. 2 and 4 at the state a step left, which the next step
  // reuses as its first RK4 stage (first same as last) while the model and (eta, nu) are the ones
  // it was computed for; a caller that edits eta or nu only costs one extra evaluation.
  struct Rates {
    Vector12d x = Vector12d::Zero();      // [eta; nu] the rates belong to
    Vector12d x_dot = Vector12d::Zero();  // [eta_dot; nu_dot] for `tau`
    Vector6d tau = Vector6d::Zero();
    std::uint64_t model_id = 0;  // 0: nothing cached
    bool guarded = false;        // the pitch guard was used in x_dot
  } rates;
};

enum class StepStatus {
  kOk,
  kNonFiniteCommand,  // NaN or infinite omega in the first n entries, or environmental force: not integrated
  kInvalidTimeStep,   // dt_s not finite and > 0: not integrated
  kNonFiniteResult,   // the integration produced NaN/inf (diverged): not committed
};
const char* to_string(StepStatus status);

class VehicleModel {
 public:
  // Throws std::invalid_argument for more than kMaxThrusters thrusters, a mass <= 0 or a mass
  // matrix that is not positive definite (load_vehicle has already rejected those with a ConfigError
  // for parameters from a file).
  explicit VehicleModel(VehicleParams params);

  const VehicleParams& params() const { return params_; }
  int thruster_count() const { return thruster_count_; }
  const Matrix6d& rigid_body_mass() const { return m_rb_; }  // M_RB
  const Matrix6d& added_mass() const { return m_a_; }        // M_A
  const Matrix6d& mass_matrix() const { return m_; }         // M = M_RB + M_A
  const Matrix6d& mass_matrix_inverse() const { return m_inv_; }
  const ThrusterMatrix& thruster_matrix() const { return b_; }  // B: column i = [d_i; p_i x d_i]

  // A state at pose eta and velocity nu, propellers stopped, with eta_dot and nu_dot filled in.
  DynamicsState make_state(const Vector6d& eta, const Vector6d& nu = Vector6d::Zero()) const;

  // True when the first thruster_count() entries are finite.
  bool valid_command(const ThrusterVector& omega_radps) const;
  // B u with u_i = omega_i |omega_i| times the thruster gains (eq. 1 left side), no limits applied.
  Vector6d tau(const ThrusterVector& omega_radps) const;

  // eq. 2 for the given propeller speeds (held as given, no limits).
  Vector6d acceleration(const Vector6d& eta, const Vector6d& nu, const ThrusterVector& omega_radps) const;
  // eq. 2 for a given generalised force.
  Vector6d acceleration_from_tau(const Vector6d& eta, const Vector6d& nu, const Vector6d& tau) const;

  // Advances `state` by dt_s (eq. 3-5, RK4): four evaluations of eq. 2 and 4, the first one reused
  // from the previous step. tau_env_G is an environmental generalised force in {G} (N, N m; the
  // sea's, see disturbance.h) added to the thrust and held over the step; state.tau stays the
  // thrust alone. On any status other than kOk the state is unchanged.
  [[nodiscard]] StepStatus step(DynamicsState& state, const ThrusterVector& omega_cmd_radps, double dt_s,
                                const Vector6d& tau_env_G = Vector6d::Zero()) const noexcept;

  // The terms of eq. 1, exposed for tests and diagnostics.
  Vector6d relative_velocity(const Vector6d& eta, const Vector6d& nu) const;  // nu_r
  Matrix6d coriolis_rigid_body(const Vector6d& nu) const;                     // C_RB(nu)
  Matrix6d coriolis_added_mass(const Vector6d& nu_r) const;                   // C_A(nu_r)
  Matrix6d damping(const Vector6d& nu_r) const;                               // D(nu_r)
  Vector6d restoring(const Vector6d& eta) const;                              // g(eta)
  double submerged_fraction(double depth_m) const;  // of the hull, at its centre's depth (1 below)
  double kinetic_energy(const Vector6d& nu) const { return 0.5 * nu.dot(m_ * nu); }

 private:
  // [eta_dot; nu_dot] of x = [eta; nu] for a generalised thrust force held constant.
  Vector12d derivative(const Vector12d& x, const Vector6d& tau, bool* guarded) const;

  VehicleParams params_;
  int thruster_count_ = 0;
  Matrix6d m_rb_;
  Matrix6d m_a_;
  Matrix6d m_;
  Matrix6d m_inv_;
  ThrusterMatrix b_;       // geometry only
  ThrusterMatrix b_gain_;  // B with each column times its thruster gain
  ThrusterVector max_omega_radps_;
  ThrusterVector max_slew_radps2_;
  Eigen::Vector3d weight_moment_arm_;  // W r_g - B r_b (N m)
  bool has_current_ = false;
  std::uint64_t id_ = 0;  // unique per constructed model (copies share it): keys DynamicsState::rates
};

// C(nu) of Kirchhoff's equations for a symmetric positive definite M = [M11 M12; M21 M22]
// (Fossen 2011, Theorem 3.2): [0, -S(M11 nu1 + M12 nu2); -S(M11 nu1 + M12 nu2), -S(M21 nu1 + M22 nu2)].
// Skew-symmetric, so nu^T C(nu) nu = 0. Gives C_RB from M_RB and C_A from M_A.
Matrix6d coriolis_matrix(const Matrix6d& mass, const Vector6d& nu);

}  // namespace devre::dynamics
