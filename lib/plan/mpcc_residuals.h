// The High-level MPCC's terms (paper eq. highf) as Ceres residual blocks, one
// class per term, each on the three control points of one knot (see
// knot_residual.h), internal to the planning layer. The weights enter as
// sqrt(weight) so that the sum of squared residuals is the paper's weighted
// objective.
//
//   MpccTrackingResidual       f_s: sqrt(w) (p_i - rho(theta_i))            (3)
//   MpccProgressResidual       f_p: sqrt(w) (v_theta,i - target), or linear (1)
//   MpccCollisionResidual      f_c: sqrt(w) max(0, c_thr - c(p_i))          (1)
//   MpccEasaResidual           f_e: sqrt(w) sqrt(eta) h(c) (|v_i| - v_thr)  (1)
//   MpccKnotLimitResidual      f_d on v_i, a_i and v_theta,i                (7)
//   MpccJerkLimitResidual      f_d on the jerk of one interval (4 blocks)   (3)
//   MpccProgressRangeResidual  f_d on theta_i in [lo, hi] (original form)   (1)
//
// Progress: the paper rewards progress linearly, f_p = -dt sum v_theta, which
// a least-squares solver cannot express. eva uses (v_theta - target)^2 with
// the target at the progress-rate limit: its derivative, -2 w (target -
// v_theta), is a reward on progress that is linear near v_theta = 0 (slope
// 2 w target) and fades to zero at the limit, where the paper's linear reward
// is stopped by the feasibility penalty instead.
//
// The original planner's progress (notes on the released code, 0.1 and 1.3):
// no progress target, a reward -w dt sum v_theta with w = 0.001, which is
// linear: MpccProgressResidual with `linear` returns r = -w dt v_theta, and
// the objective adds r itself. The released code's value is +w sum v_theta
// while its gradient is that of -w Ts sum v_theta; eva takes the gradient's
// convention (a reward) for both. Progress then comes from theta restarted
// every solve 0.4 s ahead of the nearest reference sample, kept there by
// MpccProgressRangeResidual (theta in [theta_0, T_ref + 1], weight 100).
//
// Limits: f_d(d) = (d - d_max)^3 above d_max, (d_min - d)^3 below d_min
// (paper eq. f_d), as r = sqrt(w) e^(3/2) so that r^2 = w e^3 (C1, zero
// derivative at the bound). On the magnitudes |v|, |a|, |j| by default (what
// "3 m/s" means to a user); per axis, as the paper writes it, as an option;
// quadratic hinges r = sqrt(w) e, as the released code, as another.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>

#include "collision_hinge.h"
#include "easa.h"
#include "eva/map/esdf_interpolator.h"
#include "eva/plan/reference_trajectory.h"
#include "knot_residual.h"

namespace eva::internal {

// The ESDF sample at the last position asked for: the collision and EASA
// blocks of one knot query the same point one after the other, so each knot
// owns one of these and the field is interpolated once per knot and
// evaluation. Not thread-safe (the MPCC evaluates its blocks in one thread).
// MpccObjective stores every knot's sample before each evaluation
// (Remember), so the field may change in place between evaluations (sensing
// updates it between solves). At alone would keep the old sample for a knot
// at exactly the position it had before the field changed.
class MemoizedField {
 public:
  // `derivatives_below_m`: the farthest distance at which a term using the
  // field has a cost; beyond it the gradient and Hessian are not computed
  // (left zero), since every such term and its derivatives vanish there.
  MemoizedField(const EsdfInterpolator* field, double derivatives_below_m)
      : field_(field), derivatives_below_m_(derivatives_below_m) {}
  const DistanceSample& At(const Eigen::Vector3d& p) const {
    if (!(p == position_)) {
      position_ = p;
      sample_ = field_->Evaluate(p, derivatives_below_m_);
    }
    return sample_;
  }
  // Stores the sample at p, computed by the caller as At would compute it
  // (for an evaluator that queries the field for every knot at once).
  void Remember(const Eigen::Vector3d& p, const DistanceSample& sample) const {
    position_ = p;
    sample_ = sample;
  }

 private:
  const EsdfInterpolator* field_;
  double derivatives_below_m_;
  mutable Eigen::Vector3d position_ = Eigen::Vector3d::Constant(std::nan(""));
  mutable DistanceSample sample_;
};

class MpccTrackingResidual final : public KnotResidual<MpccTrackingResidual, 3, 0, 4> {
 public:
  MpccTrackingResidual(const ReferenceTrajectory* reference, double weight, double dt_s);

 private:
  friend KnotResidual;
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const;
  const ReferenceTrajectory* reference_;
  double sqrt_weight_;
};

class MpccProgressResidual final : public KnotResidual<MpccProgressResidual, 1, 7, 1> {
 public:
  // `linear`: r = -weight dt v_theta (a linear reward, see above); else r =
  // sqrt(weight) (v_theta - target_rate).
  MpccProgressResidual(double target_rate, double weight, double dt_s, bool linear = false);
  bool linear() const { return linear_; }

 private:
  friend KnotResidual;
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const;
  double target_rate_;
  double factor_;  // sqrt(weight), or -weight dt when linear.
  bool linear_;
};

// The interval theta must stay in, set before every solve.
struct ProgressRange {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
};

class MpccProgressRangeResidual final : public KnotResidual<MpccProgressRangeResidual, 1, 3, 1> {
 public:
  // Reads *range at every evaluation (it outlives the block).
  MpccProgressRangeResidual(const ProgressRange* range, double weight, double dt_s);

 private:
  friend KnotResidual;
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const;
  const ProgressRange* range_;
  double sqrt_weight_;
};

class MpccCollisionResidual final : public KnotResidual<MpccCollisionResidual, 1, 0, 3> {
 public:
  // `absolute_gate`: collision_hinge.h.
  MpccCollisionResidual(const MemoizedField* esdf, double threshold_m, double weight, double dt_s,
                        bool absolute_gate = false);

 private:
  friend KnotResidual;
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const;
  const MemoizedField* esdf_;
  double threshold_m_;
  double sqrt_weight_;
  bool absolute_gate_;
};

class MpccEasaResidual final : public KnotResidual<MpccEasaResidual, 1, 0, 7> {
 public:
  MpccEasaResidual(const MemoizedField* esdf, const EasaParameters& parameters, double weight,
                   double dt_s);
  const EasaParameters& parameters() const { return parameters_; }
  // EvaluateAtKnot's residual and derivatives from EASA's value at the knot
  // (EvaluateEasaResiduals', for a batch of knots), to the bit.
  void EvaluateAtValue(const EasaValue& value, double* r, double* d_state) const {
    if (d_state == nullptr) return FromValue(value, r, nullptr);
    StateJacobianMap d(d_state);
    d.middleCols<kStateColumns>(kFirstStateColumn).setZero();
    FromValue(value, r, &d);
  }

 private:
  friend KnotResidual;
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const;
  void FromValue(const EasaValue& e, double* r, StateJacobianMap* d) const {
    r[0] = sqrt_weight_ * e.residual;
    if (d != nullptr) {
      d->block<1, 3>(0, 0) = sqrt_weight_ * e.d_position.transpose();
      d->block<1, 3>(0, 4) = sqrt_weight_ * e.d_velocity.transpose();
    }
  }
  const MemoizedField* esdf_;
  EasaParameters parameters_;
  double sqrt_weight_;
};

struct MpccLimits {
  double max_speed_mps = 3.0;
  double max_acceleration_mps2 = 6.0;
  double max_jerk_mps3 = 8.0;
  double min_progress_rate = 0.0;  // v_theta (reference seconds per second).
  double max_progress_rate = 2.0;
  bool per_axis = false;   // Limits per axis (the paper) instead of on magnitudes.
  bool quadratic = false;  // Quadratic hinges (the released code) instead of cubic.
};

// sqrt(weight) e^(3/2) (cubic) or sqrt(weight) e (quadratic) for the excess e
// of d over [lo, hi], and its derivative.
struct LimitValue {
  double residual;
  double derivative;
};
// Inline: they run for every limit of every knot and evaluation.
inline LimitValue CubicLimit(double d, double lo, double hi, double sqrt_weight) {
  if (d > hi) {
    const double e = d - hi;
    return {sqrt_weight * e * std::sqrt(e), 1.5 * sqrt_weight * std::sqrt(e)};
  }
  if (d < lo) {
    const double e = lo - d;
    return {sqrt_weight * e * std::sqrt(e), -1.5 * sqrt_weight * std::sqrt(e)};
  }
  return {0.0, 0.0};
}

inline LimitValue QuadraticLimit(double d, double lo, double hi, double sqrt_weight) {
  if (d > hi) return {sqrt_weight * (d - hi), sqrt_weight};
  if (d < lo) return {sqrt_weight * (lo - d), -sqrt_weight};
  return {0.0, 0.0};
}

class MpccKnotLimitResidual final : public KnotResidual<MpccKnotLimitResidual, 7, 4, 7> {
 public:
  MpccKnotLimitResidual(const MpccLimits& limits, double weight, double dt_s);

 private:
  friend KnotResidual;
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const;
  MpccLimits limits_;
  double sqrt_weight_;
};

// The jerk (x, y, z) of the interval on control points c_{i-1} .. c_{i+2},
// with `w` = JerkWeights(dt): how the objective and Evaluate below both
// compute it.
inline Eigen::Vector3d IntervalJerk(const std::array<double, 4>& w, const Eigen::Vector4d& c0,
                                    const Eigen::Vector4d& c1, const Eigen::Vector4d& c2,
                                    const Eigen::Vector4d& c3) {
  return (w[0] * c0 + w[1] * c1 + w[2] * c2 + w[3] * c3).head<3>();
}

class MpccJerkLimitResidual final : public ceres::SizedCostFunction<3, 4, 4, 4, 4> {
 public:
  using JerkJacobian = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  MpccJerkLimitResidual(const MpccLimits& limits, double weight, double dt_s);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;
  // The residuals at the interval's jerk and, when `d_jerk` is not null,
  // their derivatives with respect to it (for an evaluator that computes the
  // jerk itself; Evaluate applies the chain rule to the control points).
  void EvaluateAtJerk(const Eigen::Vector3d& jerk, double* residuals, JerkJacobian* d_jerk) const;

 private:
  MpccLimits limits_;
  double sqrt_weight_;
  std::array<double, 4> jerk_weights_;  // JerkWeights(dt).
};

// The terms' evaluations, inline: the objective calls them for every knot
// and interval of every evaluation (knot_residual.h).

// The limit of the chosen form (MpccLimits::quadratic).
inline LimitValue LimitOf(bool quadratic, double d, double lo, double hi, double sqrt_weight) {
  return quadratic ? QuadraticLimit(d, lo, hi, sqrt_weight) : CubicLimit(d, lo, hi, sqrt_weight);
}

// The limit on a 3-vector x, into residual rows [row, row + 3) and the
// Jacobian columns [column, column + 3): per axis against [-max, max], or on
// |x| <= max in the first row (the other two stay zero).
template <typename Jacobian>
[[gnu::always_inline]] inline void LimitVector(const Eigen::Vector3d& x, double max,
                                               const MpccLimits& limits, double sqrt_weight,
                                               int row, int column, double* r, Jacobian* d) {
  if (limits.per_axis) {
    for (int k = 0; k < 3; ++k) {
      const LimitValue l = LimitOf(limits.quadratic, x[k], -max, max, sqrt_weight);
      r[row + k] = l.residual;
      if (d != nullptr) (*d)(row + k, column + k) = l.derivative;
    }
    return;
  }
  r[row + 1] = r[row + 2] = 0.0;
  const double squared_norm = x.squaredNorm();
  if (squared_norm <= max * max) {  // Within the limit (no square root: most knots are).
    r[row] = 0.0;
    return;
  }
  const double norm = std::sqrt(squared_norm);
  const LimitValue l = LimitOf(limits.quadratic, norm, -1.0, max, sqrt_weight);
  r[row] = l.residual;
  if (d != nullptr && norm > 0.0)
    d->template block<1, 3>(row, column) = l.derivative * x.transpose() / norm;
}

inline bool MpccTrackingResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                               StateJacobianMap* d) const {
  const ReferenceTrajectory::Point rho = reference_->At(knot.p[3]);
  Eigen::Map<Eigen::Vector3d>(r, 3) = sqrt_weight_ * (knot.p.head<3>() - rho.position_m);
  if (d != nullptr) {
    d->block<3, 3>(0, 0) = sqrt_weight_ * Eigen::Matrix3d::Identity();
    d->block<3, 1>(0, 3) = -sqrt_weight_ * rho.derivative_mps;
  }
  return true;
}

inline bool MpccProgressResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                               StateJacobianMap* d) const {
  r[0] = factor_ * (knot.v[3] - target_rate_);
  if (d != nullptr) (*d)(0, 7) = factor_;
  return true;
}

inline bool MpccProgressRangeResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                                    StateJacobianMap* d) const {
  const LimitValue l = QuadraticLimit(knot.p[3], range_->lo, range_->hi, sqrt_weight_);
  r[0] = l.residual;
  if (d != nullptr) (*d)(0, 3) = l.derivative;
  return true;
}

inline bool MpccCollisionResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                                StateJacobianMap* d) const {
  const DistanceSample& s = esdf_->At(knot.p.head<3>());
  const HingeValue h = CollisionHinge(s.distance_m, threshold_m_, absolute_gate_);
  r[0] = sqrt_weight_ * h.residual;
  if (d != nullptr) d->block<1, 3>(0, 0) = sqrt_weight_ * h.derivative * s.gradient.transpose();
  return true;
}

inline bool MpccEasaResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                           StateJacobianMap* d) const {
  const DistanceSample& field = esdf_->At(knot.p.head<3>());
  // Beyond the threshold the residual and its derivatives are zero whatever
  // eta is (EvaluateEasa returns the same), so eta is not computed there.
  if (!(field.distance_m < parameters_.distance_threshold_m)) {
    r[0] = 0.0;
    return true;
  }
  FromValue(EvaluateEasa(field, knot.v.head<3>(), parameters_), r, d);
  return true;
}

inline bool MpccKnotLimitResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                                StateJacobianMap* d) const {
  LimitVector(knot.v.head<3>(), limits_.max_speed_mps, limits_, sqrt_weight_, 0, 4, r, d);
  LimitVector(knot.a.head<3>(), limits_.max_acceleration_mps2, limits_, sqrt_weight_, 3, 8, r, d);
  const LimitValue l = LimitOf(limits_.quadratic, knot.v[3], limits_.min_progress_rate,
                               limits_.max_progress_rate, sqrt_weight_);
  r[6] = l.residual;
  if (d != nullptr) (*d)(6, 7) = l.derivative;
  return true;
}

inline void MpccJerkLimitResidual::EvaluateAtJerk(const Eigen::Vector3d& jerk, double* residuals,
                                                  JerkJacobian* d_jerk) const {
  if (d_jerk != nullptr) d_jerk->setZero();
  LimitVector(jerk, limits_.max_jerk_mps3, limits_, sqrt_weight_, 0, 0, residuals, d_jerk);
}

}  // namespace eva::internal
