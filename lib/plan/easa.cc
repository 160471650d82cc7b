#include "plan/easa.h"

#include <cmath>

namespace eva::internal {

double EasaRiskWeight(double beta, double alpha) {
  // 2 / (1 + e^x) written to stay finite for large |x| (e^-x once: GCC
  // does not merge the two calls, exp being able to set errno).
  const double x = alpha * beta;
  if (x > 0.0) {
    const double e = std::exp(-x);
    return 2.0 * e / (1.0 + e);
  }
  return 2.0 / (1.0 + std::exp(x));
}

namespace {

// d eta / d beta from eta itself.
double RiskWeightDerivative(double eta, double alpha) { return -alpha * eta * (1.0 - 0.5 * eta); }

}  // namespace

double EasaRiskWeightDerivative(double beta, double alpha) {
  return RiskWeightDerivative(EasaRiskWeight(beta, alpha), alpha);
}

namespace {

// The original planner's form: unregularized norms, eta = 1 where |v| or
// |grad c| is below q.degenerate_below.
EasaValue EvaluateOriginalEasa(const DistanceSample& field, const Eigen::Vector3d& v,
                               const EasaParameters& q, double h) {
  EasaValue out;
  const double speed = v.norm();
  const Eigen::Vector3d& g = field.gradient;
  const double gnorm = g.norm();
  const bool degenerate = speed < q.degenerate_below || gnorm < q.degenerate_below;
  out.beta = degenerate ? 0.0 : v.dot(g) / (speed * gnorm);
  out.eta = degenerate ? 1.0 : EasaRiskWeight(out.beta, q.alpha);
  if (!(h > 0.0)) return out;
  const double sqrt_eta = std::sqrt(out.eta);
  const double excess = speed - q.speed_threshold_mps;
  out.residual = sqrt_eta * h * excess;
  // d |v| / d v = v / |v|, taken as 0 at v = 0 (where the released code
  // divides by zero).
  const Eigen::Vector3d dspeed = speed > 0.0 ? Eigen::Vector3d(v / speed) : Eigen::Vector3d::Zero();
  out.d_position = -sqrt_eta * g * excess;
  out.d_velocity = sqrt_eta * h * dspeed;
  if (degenerate) return out;
  const double dsqrt_eta = RiskWeightDerivative(out.eta, q.alpha) / (2.0 * sqrt_eta);
  const Eigen::Matrix3d& hess = field.hessian;
  const Eigen::Vector3d dbeta_dv = g / (speed * gnorm) - out.beta * v / (speed * speed);
  const Eigen::Vector3d dbeta_dp =
      hess * v / (speed * gnorm) - out.beta * (hess * g) / (gnorm * gnorm);
  out.d_position += dsqrt_eta * dbeta_dp * h * excess;
  out.d_velocity += dsqrt_eta * dbeta_dv * h * excess;
  return out;
}

}  // namespace

EasaValue EvaluateEasa(const DistanceSample& field, const Eigen::Vector3d& v,
                       const EasaParameters& q) {
  const double h = q.absolute_gate && field.distance_m <= -q.distance_threshold_m
                       ? 0.0
                       : q.distance_threshold_m - field.distance_m;
  if (q.degenerate_below > 0.0) return EvaluateOriginalEasa(field, v, q, h);
  EasaValue out;
  const double speed = std::sqrt(v.squaredNorm() + q.velocity_epsilon_mps * q.velocity_epsilon_mps);
  const Eigen::Vector3d& g = field.gradient;
  const double gnorm = std::sqrt(g.squaredNorm() + q.gradient_epsilon * q.gradient_epsilon);
  out.beta = v.dot(g) / (speed * gnorm);
  out.eta = EasaRiskWeight(out.beta, q.alpha);
  if (!(h > 0.0)) return out;  // Beyond the threshold: no cost, no gradient.

  const double sqrt_eta = std::sqrt(out.eta);
  const double excess = speed - q.speed_threshold_mps;
  out.residual = sqrt_eta * h * excess;

  // d sqrt(eta) / d beta = (d eta / d beta) / (2 sqrt(eta)).
  const double dsqrt_eta = RiskWeightDerivative(out.eta, q.alpha) / (2.0 * sqrt_eta);
  const Eigen::Matrix3d& hess = field.hessian;
  const Eigen::Vector3d dbeta_dv = g / (speed * gnorm) - out.beta * v / (speed * speed);
  const Eigen::Vector3d dbeta_dp =
      hess * v / (speed * gnorm) - out.beta * (hess * g) / (gnorm * gnorm);
  // d h / d p = -g; d |v| / d v = v / |v|.
  out.d_position = dsqrt_eta * dbeta_dp * h * excess - sqrt_eta * g * excess;
  out.d_velocity = dsqrt_eta * dbeta_dv * h * excess + sqrt_eta * h * v / speed;
  return out;
}

}  // namespace eva::internal
