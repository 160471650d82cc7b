#include "eva/plan/damped_error_bound.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace eva {

namespace {

// |lambda^2 - kp| below this (relative) is treated as critically damped.
constexpr double kCriticalTolerance = 1e-9;

enum class Damping { kUnder, kCritical, kOver };

Damping DampingOf(double kp, double lambda) {
  const double d = lambda * lambda - kp;
  if (std::abs(d) <= kCriticalTolerance * kp) return Damping::kCritical;
  return d < 0.0 ? Damping::kUnder : Damping::kOver;
}

}  // namespace

DampedErrorTransition TransitionAt(double kp, double kd, double t_s) {
  const double lambda = kd / 2.0;
  const double decay = std::exp(-lambda * t_s);
  DampedErrorTransition m;
  switch (DampingOf(kp, lambda)) {
    case Damping::kUnder: {
      const double w = std::sqrt(kp - lambda * lambda);
      m.phi = decay * (std::cos(w * t_s) + lambda / w * std::sin(w * t_s));
      m.psi = decay * std::sin(w * t_s) / w;
      break;
    }
    case Damping::kCritical:
      m.phi = decay * (1.0 + lambda * t_s);
      m.psi = decay * t_s;
      break;
    case Damping::kOver: {
      const double b = std::sqrt(lambda * lambda - kp);
      m.phi = decay * (std::cosh(b * t_s) + lambda / b * std::sinh(b * t_s));
      m.psi = decay * std::sinh(b * t_s) / b;
      break;
    }
  }
  m.phi_dot = -kp * m.psi;
  m.psi_dot = m.phi - kd * m.psi;
  return m;
}

double PeakEnergy(double kp, double kd, const Eigen::Vector3d& e0, const Eigen::Vector3d& e0_dot,
                  const Eigen::Matrix3d& q) {
  const double a = e0.dot(q * e0);
  const double b = e0.dot(q * e0_dot);
  const double c = e0_dot.dot(q * e0_dot);
  const double lambda = kd / 2.0;
  // Stationary ratios r = phi / psi: roots of b r^2 + m r - p = 0.
  const double m = c - kp * a - kd * b;
  const double p = kp * b + kd * c;
  std::vector<double> ratios;
  if (std::abs(b) > 1e-15 * (std::abs(m) + std::abs(p) + 1e-300)) {
    const double disc = m * m + 4.0 * b * p;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      ratios = {(-m + s) / (2.0 * b), (-m - s) / (2.0 * b)};
    }
  } else if (m != 0.0) {
    ratios = {p / m};
  }
  double peak = a;  // t = 0.
  const Damping damping = DampingOf(kp, lambda);
  for (const double r : ratios) {
    const double x = r - lambda;  // w cot(wt), 1/t or b coth(bt).
    double t = -1.0;
    if (damping == Damping::kUnder) {
      const double w = std::sqrt(kp - lambda * lambda);
      t = std::atan2(w, x) / w;  // wt in (0, pi): the first period.
    } else if (damping == Damping::kCritical) {
      if (x > 0.0) t = 1.0 / x;
    } else {
      const double beta = std::sqrt(lambda * lambda - kp);
      if (x > beta) t = std::atanh(beta / x) / beta;  // coth > 1.
    }
    if (!(t > 0.0) || !std::isfinite(t)) continue;
    const DampedErrorTransition tr = TransitionAt(kp, kd, t);
    const Eigen::Vector3d e = tr.phi * e0 + tr.psi * e0_dot;
    peak = std::max(peak, e.dot(q * e));
  }
  return peak;
}

}  // namespace eva
