#include "easa.h"

#include <algorithm>
#include <cmath>

namespace eva::internal {

namespace {

// eta = 2 / (1 + e^x) from x = alpha beta and e = e^-|x|, written to stay
// finite for large |x|: 2 e / (1 + e) for x > 0.
double RiskWeightOf(double x, double e) { return x > 0.0 ? 2.0 * e / (1.0 + e) : 2.0 / (1.0 + e); }

}  // namespace

double EasaRiskWeight(double beta, double alpha) {
  const double x = alpha * beta;
  return RiskWeightOf(x, std::exp(-std::abs(x)));
}

namespace {

// d eta / d beta from eta itself.
double RiskWeightDerivative(double eta, double alpha) { return -alpha * eta * (1.0 - 0.5 * eta); }

// d sqrt(eta) / d beta = (d eta / d beta) / (2 sqrt(eta)) = -alpha sqrt(eta)
// (1 - eta / 2) / 2, eta / sqrt(eta) being sqrt(eta): no division.
double SqrtRiskWeightDerivative(double eta, double sqrt_eta, double alpha) {
  return -0.5 * alpha * sqrt_eta * (1.0 - 0.5 * eta);
}

// The derivatives of beta = <v, g> / (|v| |g|) (norms as the caller takes
// them, inverse_speed = 1 / |v|, inverse_gnorm = 1 / |g|), with H the ESDF
// Hessian: d beta / d v = g / (|v| |g|) - beta v / |v|^2 and d beta / d p =
// H v / (|v| |g|) - beta H g / |g|^2. By the norms' reciprocals, computed
// once: the division is the slow operation here (a profile of the flights
// had EASA's divisions as most of its time).
struct CosineDerivatives {
  Eigen::Vector3d d_velocity, d_position;
};
CosineDerivatives CosineDerivativesOf(const Eigen::Vector3d& v, const Eigen::Vector3d& g,
                                      const Eigen::Matrix3d& hess, double beta,
                                      double inverse_speed, double inverse_gnorm) {
  const double inverse_product = inverse_speed * inverse_gnorm;
  const double beta_over_speed2 = beta * inverse_speed * inverse_speed;
  const double beta_over_gnorm2 = beta * inverse_gnorm * inverse_gnorm;
  return {g * inverse_product - v * beta_over_speed2,
          hess * v * inverse_product - (hess * g) * beta_over_gnorm2};
}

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
  // d |v| / d v = v / |v|, taken as 0 at v = 0 (where the released code
  // divides by zero).
  const double inverse_speed = speed > 0.0 ? 1.0 / speed : 0.0;
  const double inverse_gnorm = degenerate ? 0.0 : 1.0 / gnorm;
  out.beta = degenerate ? 0.0 : v.dot(g) * (inverse_speed * inverse_gnorm);
  out.eta = degenerate ? 1.0 : EasaRiskWeight(out.beta, q.alpha);
  if (!(h > 0.0)) return out;
  const double sqrt_eta = std::sqrt(out.eta);
  const double excess = speed - q.speed_threshold_mps;
  out.residual = sqrt_eta * h * excess;
  out.d_position = -sqrt_eta * g * excess;
  out.d_velocity = sqrt_eta * h * inverse_speed * v;
  if (degenerate) return out;
  const double dsqrt_eta = SqrtRiskWeightDerivative(out.eta, sqrt_eta, q.alpha) * h * excess;
  const CosineDerivatives dbeta =
      CosineDerivativesOf(v, g, field.hessian, out.beta, inverse_speed, inverse_gnorm);
  out.d_position += dsqrt_eta * dbeta.d_position;
  out.d_velocity += dsqrt_eta * dbeta.d_velocity;
  return out;
}

// h(c) = max(0, threshold - c) (0 deeper than -threshold with absolute_gate).
double Hinge(const DistanceSample& field, const EasaParameters& q) {
  return q.absolute_gate && field.distance_m <= -q.distance_threshold_m
             ? 0.0
             : q.distance_threshold_m - field.distance_m;
}

// The regularized form in three steps, so that many knots can run each step
// in turn (EvaluateEasaResiduals): the step before exp, exp, the step after.
// A knot's chain of divisions, square roots and exp is long and each step
// needs the one before; side by side, the knots' chains overlap.
struct EasaCosine {
  double speed, inverse_speed, inverse_gnorm, beta;
};

EasaCosine CosineOf(const DistanceSample& field, const Eigen::Vector3d& v,
                    const EasaParameters& q) {
  EasaCosine c;
  c.speed = std::sqrt(v.squaredNorm() + q.velocity_epsilon_mps * q.velocity_epsilon_mps);
  const double gnorm =
      std::sqrt(field.gradient.squaredNorm() + q.gradient_epsilon * q.gradient_epsilon);
  c.inverse_speed = 1.0 / c.speed;
  c.inverse_gnorm = 1.0 / gnorm;
  c.beta = v.dot(field.gradient) * (c.inverse_speed * c.inverse_gnorm);
  return c;
}

// out.eta and out.beta set; the residual and its derivatives where h > 0.
void FinishEasa(const DistanceSample& field, const Eigen::Vector3d& v, const EasaParameters& q,
                const EasaCosine& c, double h, EasaValue* out) {
  if (!(h > 0.0)) return;  // Beyond the threshold: no cost, no gradient.
  const Eigen::Vector3d& g = field.gradient;
  const double sqrt_eta = std::sqrt(out->eta);
  const double excess = c.speed - q.speed_threshold_mps;
  out->residual = sqrt_eta * h * excess;
  const double dsqrt_eta = SqrtRiskWeightDerivative(out->eta, sqrt_eta, q.alpha) * h * excess;
  const CosineDerivatives dbeta =
      CosineDerivativesOf(v, g, field.hessian, c.beta, c.inverse_speed, c.inverse_gnorm);
  // d h / d p = -g; d |v| / d v = v / |v|.
  out->d_position = dsqrt_eta * dbeta.d_position - sqrt_eta * excess * g;
  out->d_velocity = dsqrt_eta * dbeta.d_velocity + sqrt_eta * h * c.inverse_speed * v;
}

}  // namespace

EasaValue EvaluateEasa(const DistanceSample& field, const Eigen::Vector3d& v,
                       const EasaParameters& q) {
  const double h = Hinge(field, q);
  if (q.degenerate_below > 0.0) return EvaluateOriginalEasa(field, v, q, h);
  EasaValue out;
  const EasaCosine c = CosineOf(field, v, q);
  out.beta = c.beta;
  out.eta = EasaRiskWeight(c.beta, q.alpha);
  FinishEasa(field, v, q, c, h, &out);
  return out;
}

void EvaluateEasaResiduals(const DistanceSample* fields, const Eigen::Vector3d* velocities_mps,
                           int count, const EasaParameters& q, EasaValue* out) {
  constexpr int kChunk = 16;
  for (int first = 0; first < count; first += kChunk) {
    const int end = std::min(count, first + kChunk);
    // The knots below the threshold, and their cosines.
    int active[kChunk];
    EasaCosine cosine[kChunk];
    double x[kChunk], e[kChunk];
    int n = 0;
    for (int i = first; i < end; ++i) {
      out[i] = EasaValue{};
      if (!(fields[i].distance_m < q.distance_threshold_m)) continue;
      if (q.degenerate_below > 0.0) {
        out[i] = EvaluateEasa(fields[i], velocities_mps[i], q);
        continue;
      }
      active[n] = i;
      cosine[n] = CosineOf(fields[i], velocities_mps[i], q);
      x[n] = q.alpha * cosine[n].beta;
      ++n;
    }
    for (int k = 0; k < n; ++k) e[k] = std::exp(-std::abs(x[k]));
    for (int k = 0; k < n; ++k) {
      const int i = active[k];
      out[i].beta = cosine[k].beta;
      out[i].eta = RiskWeightOf(x[k], e[k]);
      FinishEasa(fields[i], velocities_mps[i], q, cosine[k], Hinge(fields[i], q), &out[i]);
    }
  }
}

}  // namespace eva::internal
