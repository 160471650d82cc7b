// The error of a PD-controlled point held at a fixed target, and SDDM's
// trajectory bound on it.
//
// e'' = -kp e - kd e' (kp, kd > 0; SDDM: kp = 2 k_v, kd = zeta) has the
// solution e(t) = phi(t) e0 + psi(t) e0' with, for lambda = kd / 2:
//   underdamped (lambda^2 < kp, w = sqrt(kp - lambda^2)):
//       phi = exp(-lambda t) (cos wt + lambda/w sin wt),  psi = exp(-lambda t) sin(wt) / w
//   critically damped:  phi = exp(-lambda t) (1 + lambda t), psi = exp(-lambda t) t
//   overdamped (b = sqrt(lambda^2 - kp)): the same with cosh and sinh of bt,
// and e'(t) = -kp psi e0 + (phi - kd psi) e0' (the transition matrix commutes
// with the system matrix).
//
// PeakEnergy is eta_max = max over t >= 0 of e(t)^T Q e(t) in closed form:
// setting the derivative to zero gives, in r = phi / psi,
//   B r^2 + (C - kp A - kd B) r - (kp B + kd C) = 0,
// A = e0^T Q e0, B = e0^T Q e0', C = e0'^T Q e0', and r maps back to t in each
// damping case (r = w cot(wt) + lambda, 1/t + lambda, b coth(bt) + lambda).
// In the underdamped case later stationary points repeat the first ones
// scaled by exp(-2 lambda pi / w) < 1, so the first period suffices. The
// maximum is taken over t = 0 and the stationary times.
#pragma once

#include <Eigen/Core>

namespace eva {

struct DampedErrorTransition {
  double phi = 1.0, psi = 0.0;          // e(t) = phi e0 + psi e0'.
  double phi_dot = 0.0, psi_dot = 1.0;  // e'(t) = phi_dot e0 + psi_dot e0'.
};

// Requires kp > 0, kd > 0, t >= 0.
DampedErrorTransition TransitionAt(double kp, double kd, double t_s);

// Q symmetric positive definite.
double PeakEnergy(double kp, double kd, const Eigen::Vector3d& e0, const Eigen::Vector3d& e0_dot,
                  const Eigen::Matrix3d& q);

}  // namespace eva
