#include "eva/sim/quadrotor_vehicle.h"

#include <algorithm>
#include <cmath>

#include "eva/common/error.h"
#include "eva/log/trajectory.h"

namespace eva {

bool QuadrotorOptions::IsValid(std::string* error) const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  std::string e;
  if (!positive(mass_kg) || !positive(gravity_mps2)) {
    e = "mass and gravity must be positive";
  } else if (!non_negative(drag_coefficient_kgpm)) {
    e = "drag coefficient must be zero or positive";
  } else if (!positive(thrust_time_constant_s) || !positive(attitude_time_constant_s) ||
             !positive(physics_dt_s)) {
    e = "time constants and physics_dt_s must be positive";
  } else if (!non_negative(min_thrust_to_weight) || !(max_thrust_to_weight > 1.0) ||
             !std::isfinite(max_thrust_to_weight) || min_thrust_to_weight >= 1.0) {
    e = "thrust limits must bracket the weight (min < 1 < max)";
  } else if (!positive(max_tilt_rad) || max_tilt_rad >= M_PI / 2) {
    e = "max_tilt_rad must be in (0, pi/2)";
  } else if (!position_gain.allFinite() || !velocity_gain.allFinite() ||
             (position_gain.array() <= 0).any() || (velocity_gain.array() <= 0).any()) {
    e = "gains must be positive";
  } else if (!non_negative(position_noise_m) || !non_negative(velocity_noise_mps)) {
    e = "noise levels must be zero or positive";
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = "quadrotor: " + e;
  return false;
}

namespace {

const QuadrotorOptions& Validated(const QuadrotorOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  return options;
}

// Rotation vector of a unit quaternion (angle in (-pi, pi]).
Eigen::Vector3d LogOf(Eigen::Quaterniond q) {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d axis = q.vec();
  const double s = axis.norm();
  if (s < 1e-12) return 2.0 * axis;
  return axis * (2.0 * std::atan2(s, q.w()) / s);
}

}  // namespace

struct QuadrotorVehicle::Derivative {
  Eigen::Vector3d dp, dv;
  Eigen::Vector4d dq;  // Of the coefficients (x, y, z, w).
  double dthrust;
};

QuadrotorVehicle::QuadrotorVehicle(const QuadrotorOptions& options)
    : options_(Validated(options)), rng_(options.seed) {}

void QuadrotorVehicle::Reset(const VehicleState& state) {
  state_ = state;
  state_.orientation = OrientationFromYaw(YawOf(state.orientation));
  thrust_n_ = options_.mass_kg * options_.gravity_mps2;
  state_.acceleration_mps2.setZero();
}

double QuadrotorVehicle::Gaussian() {
  // Box-Muller on the engine's own bits: the same numbers on every platform.
  constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
  const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * kScale;
  const double u2 = static_cast<double>(rng_() >> 11) * kScale;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

void QuadrotorVehicle::Step(const VehicleCommand& c, double duration_s) {
  const QuadrotorOptions& o = options_;
  const double m = o.mass_kg, g = o.gravity_mps2;
  const Eigen::Vector3d e3 = Eigen::Vector3d::UnitZ();

  // Controller on the estimated state.
  Eigen::Vector3d p_est = state_.position_m, v_est = state_.velocity_mps;
  if (o.position_noise_m > 0.0 || o.velocity_noise_mps > 0.0) {
    for (int a = 0; a < 3; ++a) p_est[a] += o.position_noise_m * Gaussian();
    for (int a = 0; a < 3; ++a) v_est[a] += o.velocity_noise_mps * Gaussian();
  }
  Eigen::Vector3d force = o.position_gain.cwiseProduct(c.position_m - p_est) +
                          o.velocity_gain.cwiseProduct(c.velocity_mps - v_est) +
                          m * c.acceleration_mps2 + m * g * e3;
  // Limit the tilt: keep the vertical component, shorten the horizontal one.
  force.z() = std::max(force.z(), 0.1 * m * g);
  const double horizontal = force.head<2>().norm();
  const double max_horizontal = force.z() * std::tan(o.max_tilt_rad);
  if (horizontal > max_horizontal) force.head<2>() *= max_horizontal / horizontal;
  const Eigen::Vector3d b3 = force.normalized();
  const Eigen::Vector3d heading(std::cos(c.yaw_rad), std::sin(c.yaw_rad), 0.0);
  Eigen::Vector3d b2 = b3.cross(heading);
  if (b2.norm() < 1e-6) b2 = b3.cross(Eigen::Vector3d::UnitX());
  b2.normalize();
  Eigen::Matrix3d r_cmd;
  r_cmd << b2.cross(b3), b2, b3;
  const Eigen::Quaterniond q_cmd(r_cmd);
  const double thrust_cmd =
      std::clamp(force.dot(state_.orientation * e3), o.min_thrust_to_weight * m * g,
                 o.max_thrust_to_weight * m * g);

  const auto derivative = [&](const Eigen::Vector3d& v, const Eigen::Quaterniond& q,
                              double thrust) {
    Derivative d;
    d.dp = v;
    d.dv = (thrust / m) * (q * e3) - g * e3 - (o.drag_coefficient_kgpm / m) * v.norm() * v;
    const Eigen::Vector3d omega = LogOf(q_cmd * q.conjugate()) / o.attitude_time_constant_s;
    const Eigen::Quaterniond dq = Eigen::Quaterniond(0.0, omega.x(), omega.y(), omega.z()) * q;
    d.dq = 0.5 * dq.coeffs();
    d.dthrust = (thrust_cmd - thrust) / o.thrust_time_constant_s;
    return d;
  };

  const int steps = std::max(1, static_cast<int>(std::lround(duration_s / o.physics_dt_s)));
  const double h = duration_s / steps;
  Eigen::Vector3d p = state_.position_m, v = state_.velocity_mps;
  Eigen::Quaterniond q = state_.orientation;
  double thrust = thrust_n_;
  for (int s = 0; s < steps; ++s) {
    const auto advanced = [&](const Derivative& d, double f) {
      Eigen::Quaterniond qf;
      qf.coeffs() = q.coeffs() + f * d.dq;
      qf.normalize();
      return std::make_tuple(v + f * d.dv, qf, thrust + f * d.dthrust);
    };
    const Derivative k1 = derivative(v, q, thrust);
    const auto [v2, q2, t2] = advanced(k1, h / 2);
    const Derivative k2 = derivative(v2, q2, t2);
    const auto [v3, q3, t3] = advanced(k2, h / 2);
    const Derivative k3 = derivative(v3, q3, t3);
    const auto [v4, q4, t4] = advanced(k3, h);
    const Derivative k4 = derivative(v4, q4, t4);
    p += h / 6.0 * (k1.dp + 2.0 * k2.dp + 2.0 * k3.dp + k4.dp);
    v += h / 6.0 * (k1.dv + 2.0 * k2.dv + 2.0 * k3.dv + k4.dv);
    q.coeffs() += h / 6.0 * (k1.dq + 2.0 * k2.dq + 2.0 * k3.dq + k4.dq);
    q.normalize();
    thrust += h / 6.0 * (k1.dthrust + 2.0 * k2.dthrust + 2.0 * k3.dthrust + k4.dthrust);
  }
  state_.t_s += duration_s;
  state_.position_m = p;
  state_.velocity_mps = v;
  state_.orientation = q;
  thrust_n_ = thrust;
  state_.acceleration_mps2 = derivative(v, q, thrust).dv;
}

}  // namespace eva
