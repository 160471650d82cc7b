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

#include "eva/map/esdf_interpolator.h"
#include "eva/plan/reference_trajectory.h"
#include "plan/easa.h"
#include "plan/knot_residual.h"

namespace eva::internal {

// The ESDF sample at the last position asked for: the collision and EASA
// blocks of one knot query the same point one after the other, so each knot
// owns one of these and the field is interpolated once per knot and
// evaluation. Not thread-safe (the MPCC evaluates its blocks in one thread).
// Forget() must be called when the field may have changed in place: a knot
// at exactly the position it had before (a vehicle holding still) would
// otherwise see the old field.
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
  void Forget() { position_ = Eigen::Vector3d::Constant(std::nan("")); }

 private:
  const EsdfInterpolator* field_;
  double derivatives_below_m_;
  mutable Eigen::Vector3d position_ = Eigen::Vector3d::Constant(std::nan(""));
  mutable DistanceSample sample_;
};

class MpccTrackingResidual final : public KnotResidual<3, 0, 4> {
 public:
  MpccTrackingResidual(const ReferenceTrajectory* reference, double weight, double dt_s);

 protected:
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const override;

 private:
  const ReferenceTrajectory* reference_;
  double sqrt_weight_;
};

class MpccProgressResidual final : public KnotResidual<1, 7, 1> {
 public:
  // `linear`: r = -weight dt v_theta (a linear reward, see above); else r =
  // sqrt(weight) (v_theta - target_rate).
  MpccProgressResidual(double target_rate, double weight, double dt_s, bool linear = false);
  bool linear() const { return linear_; }

 protected:
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const override;

 private:
  double target_rate_;
  double factor_;  // sqrt(weight), or -weight dt when linear.
  bool linear_;
};

// The interval theta must stay in, set before every solve.
struct ProgressRange {
  double lo = -HUGE_VAL, hi = HUGE_VAL;
};

class MpccProgressRangeResidual final : public KnotResidual<1, 3, 1> {
 public:
  // Reads *range at every evaluation (it outlives the block).
  MpccProgressRangeResidual(const ProgressRange* range, double weight, double dt_s);

 protected:
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const override;

 private:
  const ProgressRange* range_;
  double sqrt_weight_;
};

class MpccCollisionResidual final : public KnotResidual<1, 0, 3> {
 public:
  // `absolute_gate`: collision_hinge.h.
  MpccCollisionResidual(const MemoizedField* esdf, double threshold_m, double weight, double dt_s,
                        bool absolute_gate = false);

 protected:
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const override;

 private:
  const MemoizedField* esdf_;
  double threshold_m_;
  double sqrt_weight_;
  bool absolute_gate_;
};

class MpccEasaResidual final : public KnotResidual<1, 0, 7> {
 public:
  MpccEasaResidual(const MemoizedField* esdf, const EasaParameters& parameters, double weight,
                   double dt_s);

 protected:
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const override;

 private:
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

class MpccKnotLimitResidual final : public KnotResidual<7, 4, 7> {
 public:
  MpccKnotLimitResidual(const MpccLimits& limits, double weight, double dt_s);

 protected:
  bool EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const override;

 private:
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

}  // namespace eva::internal
