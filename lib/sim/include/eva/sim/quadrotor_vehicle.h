// QuadrotorVehicle: the translational dynamics of a quadrotor with collective
// thrust and attitude, tracked by a geometric SO(3) position controller.
//
// Dynamics (world frame, z up):
//   p' = v
//   v' = (T / m) R e3 - g e3 - (k_drag / m) |v| v       quadratic drag
//   T' = (T_cmd - T) / tau_thrust,  T_cmd clamped to [T_min, T_max]
//   R' : first-order attitude response towards R_cmd, angular velocity
//        log(R_cmd R^T) / tau_attitude (world frame)
// integrated by fixed-step RK4 at physics_dt_s (1 kHz), the quaternion
// renormalized after each step.
// Controller, once per Step (the control rate), on the estimated state
// (the true one plus seeded Gaussian noise when the noise levels are set):
//   F = K_p (p_cmd - p) + K_v (v_cmd - v) + m a_cmd + m g e3, its tilt from
//   the vertical limited to max_tilt_rad; b3 = F / |F|; R_cmd from b3 and the
//   commanded yaw; T_cmd = F . (R e3) (the current body axis), as the
//   SO(3) controller of the authors' simulator (Lee et al. 2010).
// Defaults: the authors' simulator (mass 0.98 kg, drag 0.1 pi 0.26^2 kg/m,
// gains K_p (5.7, 5.7, 6.2) N/m and K_v (3.4, 3.4, 4.0) N s/m, motor time
// constant 1/30 s); the attitude time constant and thrust limits are eva's
// (the simulator models the rotor speeds and the attitude loop instead).
#pragma once

#include <cstdint>
#include <random>
#include <string>

#include "eva/sim/vehicle.h"

namespace eva {

struct QuadrotorOptions {
  double mass_kg = 0.98;
  double gravity_mps2 = 9.81;
  double drag_coefficient_kgpm = 0.0212;  // k_drag: drag force k |v|^2 (N).
  double thrust_time_constant_s = 1.0 / 30.0;
  double attitude_time_constant_s = 0.05;
  double min_thrust_to_weight = 0.1;
  double max_thrust_to_weight = 2.5;
  double max_tilt_rad = 1.0;                     // About 57 degrees.
  Eigen::Vector3d position_gain{5.7, 5.7, 6.2};  // K_p (N/m).
  Eigen::Vector3d velocity_gain{3.4, 3.4, 4.0};  // K_v (N s/m).
  double physics_dt_s = 0.001;
  // State-estimation noise seen by the controller (standard deviations, per
  // axis, independent each control step). 0: the controller sees the truth.
  double position_noise_m = 0.0;
  double velocity_noise_mps = 0.0;
  uint64_t seed = 1;

  bool IsValid(std::string* error) const;
};

class QuadrotorVehicle : public Vehicle {
 public:
  // Throws eva::Error for invalid options.
  explicit QuadrotorVehicle(const QuadrotorOptions& options);
  void Reset(const VehicleState& state) override;
  void Step(const VehicleCommand& command, double duration_s) override;
  const VehicleState& state() const override { return state_; }
  double thrust_n() const { return thrust_n_; }

 private:
  struct Derivative;
  double Gaussian();

  QuadrotorOptions options_;
  VehicleState state_;
  double thrust_n_ = 0.0;
  std::mt19937_64 rng_;
};

}  // namespace eva
