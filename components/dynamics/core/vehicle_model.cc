#include "dynamics/vehicle_model.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "dynamics/kinematics.h"

namespace devre::dynamics {
namespace {

// Subtracts C(nu) nu from k for p = M nu without forming C (Kirchhoff):
//   C(nu) nu = [w x p1; v x p1 + w x p2],  nu = (v, w), p = (p1, p2).
void subtract_coriolis(const double p[6], double v0, double v1, double v2, double w0, double w1, double w2,
                       double k[6]) {
  k[0] -= w1 * p[2] - w2 * p[1];
  k[1] -= w2 * p[0] - w0 * p[2];
  k[2] -= w0 * p[1] - w1 * p[0];
  k[3] -= v1 * p[2] - v2 * p[1] + w1 * p[5] - w2 * p[4];
  k[4] -= v2 * p[0] - v0 * p[2] + w2 * p[3] - w0 * p[5];
  k[5] -= v0 * p[1] - v1 * p[0] + w0 * p[4] - w1 * p[3];
}

bool same_bits(const Vector12d& a, const Vector12d& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * 12) == 0;
}

std::atomic<std::uint64_t> g_next_model_id{1};

}  // namespace

const char* to_string(StepStatus status) {
  switch (status) {
    case StepStatus::kOk:
      return "ok";
    case StepStatus::kNonFiniteCommand:
      return "non-finite thruster command";
    case StepStatus::kInvalidTimeStep:
      return "time step not finite and > 0";
    case StepStatus::kNonFiniteResult:
      return "integration result not finite";
  }
  return "unknown";
}

Matrix6d coriolis_matrix(const Matrix6d& mass, const Vector6d& nu) {
  const Vector6d p = mass * nu;
  Matrix6d c = Matrix6d::Zero();
  const Eigen::Matrix3d s1 = skew(p.head<3>());
  c.topRightCorner<3, 3>() = -s1;
  c.bottomLeftCorner<3, 3>() = -s1;
  c.bottomRightCorner<3, 3>() = -skew(p.tail<3>());
  return c;
}

VehicleModel::VehicleModel(VehicleParams params) : params_(std::move(params)) {
  if (!(params_.mass_kg > 0.0)) throw std::invalid_argument("vehicle mass must be > 0");
  if (params_.thrusters.size() > static_cast<std::size_t>(kMaxThrusters)) {
    throw std::invalid_argument("at most " + std::to_string(kMaxThrusters) + " thrusters, got " +
                                std::to_string(params_.thrusters.size()));
  }
  thruster_count_ = static_cast<int>(params_.thrusters.size());

  m_rb_ = rigid_body_mass_matrix(params_);
  m_a_ = added_mass_matrix(params_);
  m_ = m_rb_ + m_a_;
  const Eigen::LLT<Matrix6d> llt(m_);
  if (llt.info() != Eigen::Success)
    throw std::invalid_argument("mass matrix M_RB + M_A is not positive definite");
  m_inv_ = llt.solve(Matrix6d::Identity());  // eq. 2: M^-1 once, a step only multiplies

  b_.setZero();
  b_gain_.setZero();
  max_omega_radps_.setZero();
  max_slew_radps2_.setZero();
  for (int i = 0; i < thruster_count_; ++i) {
    const ThrusterParams& t = params_.thrusters[static_cast<std::size_t>(i)];
    b_.col(i).head<3>() = t.direction_G;                        // force
    b_.col(i).tail<3>() = t.position_G_m.cross(t.direction_G);  // moment about the origin
    b_gain_.col(i) = b_.col(i) * t.gain_n_per_radps2;
    max_omega_radps_(i) = t.max_omega_radps;
    max_slew_radps2_(i) = t.max_slew_radps2;
  }
  weight_moment_arm_ = params_.weight_n() * params_.cog_G_m - params_.buoyancy_n * params_.cob_G_m;
  has_current_ = !params_.current_E_mps.isZero(0.0);
  id_ = g_next_model_id.fetch_add(1, std::memory_order_relaxed);
}

DynamicsState VehicleModel::make_state(const Vector6d& eta, const Vector6d& nu) const {
  DynamicsState s;
  s.eta = normalize_pose(eta);
  s.nu = nu;
  s.rates.x << s.eta, s.nu;
  s.rates.x_dot = derivative(s.rates.x, Vector6d::Zero(), &s.rates.guarded);
  s.rates.model_id = id_;
  s.eta_dot = s.rates.x_dot.head<6>();
  s.nu_dot = s.rates.x_dot.tail<6>();
  return s;
}

bool VehicleModel::valid_command(const ThrusterVector& omega_radps) const {
  return omega_radps.head(thruster_count_).allFinite();
}

Vector6d VehicleModel::tau(const ThrusterVector& omega_radps) const {
  // u_i = omega_i |omega_i|: the sign carries the thrust direction (eq. 1, B u).
  return b_gain_.lazyProduct(omega_radps.cwiseProduct(omega_radps.cwiseAbs()));
}

Vector6d VehicleModel::relative_velocity(const Vector6d& eta, const Vector6d& nu) const {
  Vector6d nu_r = nu;
  if (has_current_) nu_r.head<3>() -= AttitudeTrig(eta.tail<3>()).to_G(params_.current_E_mps);
  return nu_r;
}

Matrix6d VehicleModel::coriolis_rigid_body(const Vector6d& nu) const {
  return coriolis_matrix(m_rb_, nu);
}

Matrix6d VehicleModel::coriolis_added_mass(const Vector6d& nu_r) const {
  return coriolis_matrix(m_a_, nu_r);
}

Matrix6d VehicleModel::damping(const Vector6d& nu_r) const {
  return (params_.damping_linear + params_.damping_quadratic.cwiseProduct(nu_r.cwiseAbs()) +
          std::abs(nu_r(0)) * params_.damping_lift)
      .asDiagonal();
}

double VehicleModel::submerged_fraction(double depth_m) const {
  if (!params_.terms.surface) return 1.0;
  const double h = params_.dimensions_m.z();
  return std::clamp((depth_m + 0.5 * h) / h, 0.0, 1.0);
}

Vector6d VehicleModel::restoring(const Vector6d& eta) const {
  // Weight W at r_g and buoyancy B at r_b, both vertical in {E} (Fossen 2011 eq. 4.6); B scaled
  // by the submerged fraction at the surface.
  const Eigen::Vector3d k = AttitudeTrig(eta.tail<3>()).down_G();
  const double f = submerged_fraction(eta(2));
  Vector6d g;
  g.head<3>() = -(params_.weight_n() - f * params_.buoyancy_n) * k;
  g.tail<3>() = -(params_.weight_n() * params_.cog_G_m - f * params_.buoyancy_n * params_.cob_G_m).cross(k);
  return g;
}

Vector6d VehicleModel::acceleration(const Vector6d& eta, const Vector6d& nu,
                                    const ThrusterVector& omega_radps) const {
  return acceleration_from_tau(eta, nu, tau(omega_radps));
}

Vector6d VehicleModel::acceleration_from_tau(const Vector6d& eta, const Vector6d& nu,
                                             const Vector6d& tau) const {
  Vector12d x;
  x << eta, nu;
  return derivative(x, tau, nullptr).tail<6>();
}

Vector12d VehicleModel::derivative(const Vector12d& x, const Vector6d& tau, bool* guarded) const {
  const Vector6d nu = x.tail<6>();
  const AttitudeTrig trig(x.segment<3>(3));
  const double u = nu(0), v = nu(1), w = nu(2), p = nu(3), q = nu(4), r = nu(5);

  // nu_r = nu - [R^T v_c; 0]
  Eigen::Vector3d current_G = Eigen::Vector3d::Zero();
  if (has_current_) current_G = trig.to_G(params_.current_E_mps);
  const double ur = u - current_G.x(), vr = v - current_G.y(), wr = w - current_G.z();

  const double wet = submerged_fraction(x(2));  // 1 below the surface
  double k[6] = {wet * tau(0), wet * tau(1), wet * tau(2), wet * tau(3), wet * tau(4), wet * tau(5)};  // K = B u - C nu - D nu - g
  if (params_.terms.coriolis) {
    double p_rb[6];  // M_RB nu
    for (int i = 0; i < 6; ++i) {
      p_rb[i] = m_rb_(i, 0) * u + m_rb_(i, 1) * v + m_rb_(i, 2) * w + m_rb_(i, 3) * p + m_rb_(i, 4) * q +
                m_rb_(i, 5) * r;
    }
    subtract_coriolis(p_rb, u, v, w, p, q, r, k);  // C_RB(nu) nu
    const Vector6d& a = params_.added_mass;
    const double p_a[6] = {a(0) * ur, a(1) * vr, a(2) * wr, a(3) * p, a(4) * q, a(5) * r};  // M_A nu_r
    subtract_coriolis(p_a, ur, vr, wr, p, q, r, k);                                         // C_A(nu_r) nu_r
  }
  if (params_.terms.damping) {  // D(nu_r) nu_r, diagonal; the lift terms grow with |u_r|
    const Vector6d& dl = params_.damping_linear;
    const Vector6d& dq = params_.damping_quadratic;
    const Vector6d& lift = params_.damping_lift;
    const double n[6] = {ur, vr, wr, p, q, r};
    const double speed = std::abs(ur);
    for (int i = 0; i < 6; ++i) k[i] -= (dl(i) + dq(i) * std::abs(n[i]) + lift(i) * speed) * n[i];
  }
  if (params_.terms.restoring) {  // g(eta): W at r_g, B at r_b, vertical in {E}
    const Eigen::Vector3d down = trig.down_G();
    const double net = params_.weight_n() - wet * params_.buoyancy_n;
    const Eigen::Vector3d a = wet == 1.0 ? weight_moment_arm_
                                         : Eigen::Vector3d(params_.weight_n() * params_.cog_G_m -
                                                           wet * params_.buoyancy_n * params_.cob_G_m);
    k[0] += net * down.x();
    k[1] += net * down.y();
    k[2] += net * down.z();
    k[3] += a.y() * down.z() - a.z() * down.y();
    k[4] += a.z() * down.x() - a.x() * down.z();
    k[5] += a.x() * down.y() - a.y() * down.x();
  }
  if (has_current_) {
    // M_A nu_r_dot = M_A (nu_dot - d/dt [R^T v_c; 0]) with d/dt (R^T v_c) = -omega x (R^T v_c).
    const Eigen::Vector3d& c = current_G;
    k[0] -= params_.added_mass(0) * (q * c.z() - r * c.y());
    k[1] -= params_.added_mass(1) * (r * c.x() - p * c.z());
    k[2] -= params_.added_mass(2) * (p * c.y() - q * c.x());
  }

  Vector12d dx;
  bool hit = false;
  dx.head<6>() = trig.pose_rate(nu, &hit);  // eq. 4 (with the pitch guard)
  if (guarded != nullptr && hit) *guarded = true;
  for (int i = 0; i < 6; ++i) {  // eq. 2: M^-1 K
    dx(6 + i) = m_inv_(i, 0) * k[0] + m_inv_(i, 1) * k[1] + m_inv_(i, 2) * k[2] + m_inv_(i, 3) * k[3] +
                m_inv_(i, 4) * k[4] + m_inv_(i, 5) * k[5];
  }
  return dx;
}

StepStatus VehicleModel::step(DynamicsState& state, const ThrusterVector& omega_cmd_radps, double dt_s,
                              const Vector6d& tau_env_G) const noexcept {
  if (!(std::isfinite(dt_s) && dt_s > 0.0)) return StepStatus::kInvalidTimeStep;
  if (!valid_command(omega_cmd_radps) || !tau_env_G.allFinite()) return StepStatus::kNonFiniteCommand;

  // Propellers: command limited to +/-max_omega, speed slewing towards it, held over the step.
  ThrusterVector omega = ThrusterVector::Zero();
  bool saturated = false;
  for (int i = 0; i < thruster_count_; ++i) {
    const double limit = max_omega_radps_(i);
    const double cmd = std::clamp(omega_cmd_radps(i), -limit, limit);
    saturated = saturated || cmd != omega_cmd_radps(i);
    const double max_change = max_slew_radps2_(i) * dt_s;
    omega(i) = state.omega_radps(i) + std::clamp(cmd - state.omega_radps(i), -max_change, max_change);
  }
  const Vector6d thrust_G = tau(omega);
  const Vector6d tau_G = thrust_G + tau_env_G;

  // eq. 3 and 5: classic RK4 on x = [eta; nu].
  Vector12d x;
  x << state.eta, state.nu;
  bool guarded = false;
  Vector12d k1;
  if (state.rates.model_id == id_ && same_bits(state.rates.x, x)) {
    // First same as last: the previous step evaluated eq. 2 and 4 here; eq. 2 is affine in tau,
    // which derivative() scales by the submerged fraction (thrust and the sea's force act on the
    // wetted hull), so the correction for a new tau is scaled by it too.
    k1 = state.rates.x_dot;
    if (tau_G != state.rates.tau) {
      k1.tail<6>() += submerged_fraction(x(2)) * m_inv_.lazyProduct(tau_G - state.rates.tau);
    }
    guarded = state.rates.guarded;
  } else {
    k1 = derivative(x, tau_G, &guarded);
  }
  const Vector12d k2 = derivative(x + (0.5 * dt_s) * k1, tau_G, &guarded);
  const Vector12d k3 = derivative(x + (0.5 * dt_s) * k2, tau_G, &guarded);
  const Vector12d k4 = derivative(x + dt_s * k3, tau_G, &guarded);
  x += (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  x.head<6>() = normalize_pose(x.head<6>());

  bool end_guarded = false;
  const Vector12d x_dot = derivative(x, tau_G, &end_guarded);  // (eta_dot, nu_dot) at the new state
  if (!x.allFinite() || !x_dot.allFinite()) return StepStatus::kNonFiniteResult;

  state.eta = x.head<6>();
  state.nu = x.tail<6>();
  state.eta_dot = x_dot.head<6>();
  state.nu_dot = x_dot.tail<6>();
  state.tau = thrust_G;
  state.omega_radps = omega;
  state.rates.x = x;
  state.rates.x_dot = x_dot;
  state.rates.tau = tau_G;
  state.rates.model_id = id_;
  state.rates.guarded = end_guarded;
  ++state.step;
  if (guarded) ++state.pitch_guard_steps;
  if (saturated) ++state.saturated_steps;
  return StepStatus::kOk;
}

}  // namespace devre::dynamics
