// The environmental adaptive safety aware (EASA) term of the paper, eq. (fe),
// at one knot, internal to the planning layer:
//   f_e = eta(beta) F_c(c(p)) (|v| - v_thr)^2,
//   eta(beta) = 2 / (1 + exp(alpha beta)),  beta = <v, grad c> / (|v| |grad c|),
// with F_c the hinge of eq. (Fc) at EASA's own distance threshold. beta is the
// cosine between the velocity and the ESDF gradient (which points away from
// obstacles): flying straight at an obstacle beta = -1 and eta is near 2,
// flying away beta = 1 and eta is near 0.
//
// As a least-squares residual r = sqrt(eta) h(c) (|v| - v_thr), h(c) =
// max(0, threshold - c), so that r^2 = f_e. Its derivative uses the full ESDF
// Hessian H through d beta / d p = H v / (|v| |g|) - beta H g / |g|^2, and
// d eta / d beta = -alpha eta (1 - eta / 2) = -2 alpha e^(alpha beta) /
// (1 + e^(alpha beta))^2. The paper's eq. (fe_d) prints this first factor
// with a + sign; the authors corrected it in their code (commit 48eac1e). eva
// uses the correct sign, which the tests check against finite differences.
//
// Numerically safe everywhere: the norms are regularized, |v| -> sqrt(|v|^2 +
// eps_v^2) and |g| -> sqrt(|g|^2 + eps_g^2), so that at hover (v = 0) and on
// the medial axis of a corridor (g = 0) beta tends smoothly to 0 (eta = 1, no
// preferred direction) with finite derivatives. Far from obstacles (c >=
// threshold) the residual and its derivatives are exactly 0. Never NaN.
//
// The original planner's form (degenerate_below > 0; notes on the released
// code, 1.3 and 10.2): the norms are not regularized, and where |v| or |grad
// c| is below degenerate_below, eta is taken as 1 (and its derivative as 0).
// The released code divides by |v| there and gives NaN at hover; eva takes
// d |v| / d v = 0 at v = 0 instead. With absolute_gate, as the released code,
// no cost deeper than -threshold inside an obstacle (|c| < d1).
#pragma once

#include <Eigen/Core>

#include "eva/map/esdf_interpolator.h"

namespace eva::internal {

struct EasaParameters {
  double alpha = 3.0;                 // Steepness of eta (the original's K).
  double speed_threshold_mps = 0.1;   // v_thr.
  double distance_threshold_m = 2.0;  // F_c's threshold for EASA (the original's d1).
  double velocity_epsilon_mps = 0.05;
  double gradient_epsilon = 0.05;
  // Above 0: the original planner's form (see above) instead of the
  // regularized norms.
  double degenerate_below = 0.0;
  bool absolute_gate = false;
};

// eta(beta) and d eta / d beta.
double EasaRiskWeight(double beta, double alpha);
double EasaRiskWeightDerivative(double beta, double alpha);

struct EasaValue {
  double residual = 0.0;                                 // sqrt(eta) h(c) (|v| - v_thr).
  Eigen::Vector3d d_position = Eigen::Vector3d::Zero();  // d residual / d p.
  Eigen::Vector3d d_velocity = Eigen::Vector3d::Zero();  // d residual / d v.
  double eta = 1.0;
  double beta = 0.0;
};

// `field` is the ESDF sample (distance, gradient, Hessian) at the knot's position.
EasaValue EvaluateEasa(const DistanceSample& field, const Eigen::Vector3d& velocity_mps,
                       const EasaParameters& parameters);

// EvaluateEasa at `count` knots at once, for the residual and its
// derivatives: out[i] is EvaluateEasa(fields[i], velocities_mps[i]) to the
// bit where fields[i] is nearer than the distance threshold, and EasaValue{}
// (no cost, eta 1, beta 0) elsewhere, where the residual and its derivatives
// are zero whatever eta is. Faster than a loop over EvaluateEasa: the knots'
// chains of divisions, square roots and exp overlap.
void EvaluateEasaResiduals(const DistanceSample* fields, const Eigen::Vector3d* velocities_mps,
                           int count, const EasaParameters& parameters, EasaValue* out);

}  // namespace eva::internal
