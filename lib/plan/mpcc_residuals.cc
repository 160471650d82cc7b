#include "plan/mpcc_residuals.h"

#include <cmath>

#include "plan/collision_hinge.h"

namespace eva::internal {

MpccTrackingResidual::MpccTrackingResidual(const ReferenceTrajectory* reference, double weight,
                                           double dt_s)
    : KnotResidual(dt_s), reference_(reference), sqrt_weight_(std::sqrt(weight)) {}

bool MpccTrackingResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                        StateJacobianMap* d) const {
  const ReferenceTrajectory::Point rho = reference_->At(knot.p[3]);
  Eigen::Map<Eigen::Vector3d>(r, 3) = sqrt_weight_ * (knot.p.head<3>() - rho.position_m);
  if (d != nullptr) {
    d->block<3, 3>(0, 0) = sqrt_weight_ * Eigen::Matrix3d::Identity();
    d->block<3, 1>(0, 3) = -sqrt_weight_ * rho.derivative_mps;
  }
  return true;
}

MpccProgressResidual::MpccProgressResidual(double target_rate, double weight, double dt_s,
                                           bool linear)
    : KnotResidual(dt_s),
      target_rate_(linear ? 0.0 : target_rate),
      factor_(linear ? -weight * dt_s : std::sqrt(weight)),
      linear_(linear) {}

bool MpccProgressResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                        StateJacobianMap* d) const {
  r[0] = factor_ * (knot.v[3] - target_rate_);
  if (d != nullptr) (*d)(0, 7) = factor_;
  return true;
}

MpccProgressRangeResidual::MpccProgressRangeResidual(const ProgressRange* range, double weight,
                                                     double dt_s)
    : KnotResidual(dt_s), range_(range), sqrt_weight_(std::sqrt(weight)) {}

bool MpccProgressRangeResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                             StateJacobianMap* d) const {
  const LimitValue l = QuadraticLimit(knot.p[3], range_->lo, range_->hi, sqrt_weight_);
  r[0] = l.residual;
  if (d != nullptr) (*d)(0, 3) = l.derivative;
  return true;
}

MpccCollisionResidual::MpccCollisionResidual(const MemoizedField* esdf, double threshold_m,
                                             double weight, double dt_s, bool absolute_gate)
    : KnotResidual(dt_s),
      esdf_(esdf),
      threshold_m_(threshold_m),
      sqrt_weight_(std::sqrt(weight)),
      absolute_gate_(absolute_gate) {}

bool MpccCollisionResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                         StateJacobianMap* d) const {
  const DistanceSample& s = esdf_->At(knot.p.head<3>());
  const HingeValue h = CollisionHinge(s.distance_m, threshold_m_, absolute_gate_);
  r[0] = sqrt_weight_ * h.residual;
  if (d != nullptr) d->block<1, 3>(0, 0) = sqrt_weight_ * h.derivative * s.gradient.transpose();
  return true;
}

MpccEasaResidual::MpccEasaResidual(const MemoizedField* esdf, const EasaParameters& parameters,
                                   double weight, double dt_s)
    : KnotResidual(dt_s), esdf_(esdf), parameters_(parameters), sqrt_weight_(std::sqrt(weight)) {}

bool MpccEasaResidual::EvaluateKnot(const MpccKnot& knot, double* r, StateJacobianMap* d) const {
  const DistanceSample& field = esdf_->At(knot.p.head<3>());
  // Beyond the threshold the residual and its derivatives are zero whatever
  // eta is (EvaluateEasa returns the same), so eta is not computed there.
  if (!(field.distance_m < parameters_.distance_threshold_m)) {
    r[0] = 0.0;
    return true;
  }
  const EasaValue e = EvaluateEasa(field, knot.v.head<3>(), parameters_);
  r[0] = sqrt_weight_ * e.residual;
  if (d != nullptr) {
    d->block<1, 3>(0, 0) = sqrt_weight_ * e.d_position.transpose();
    d->block<1, 3>(0, 4) = sqrt_weight_ * e.d_velocity.transpose();
  }
  return true;
}

namespace {

LimitValue Limit(bool quadratic, double d, double lo, double hi, double sqrt_weight) {
  return quadratic ? QuadraticLimit(d, lo, hi, sqrt_weight) : CubicLimit(d, lo, hi, sqrt_weight);
}

// The limit on a 3-vector x, into residual rows [row, row + 3) and the
// Jacobian columns [column, column + 3): per axis against [-max, max], or on
// |x| <= max in the first row (the other two stay zero).
template <typename Jacobian>
void LimitVector(const Eigen::Vector3d& x, double max, const MpccLimits& limits, double sqrt_weight,
                 int row, int column, double* r, Jacobian* d) {
  if (limits.per_axis) {
    for (int k = 0; k < 3; ++k) {
      const LimitValue l = Limit(limits.quadratic, x[k], -max, max, sqrt_weight);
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
  const LimitValue l = Limit(limits.quadratic, norm, -1.0, max, sqrt_weight);
  r[row] = l.residual;
  if (d != nullptr && norm > 0.0)
    d->template block<1, 3>(row, column) = l.derivative * x.transpose() / norm;
}

}  // namespace

MpccKnotLimitResidual::MpccKnotLimitResidual(const MpccLimits& limits, double weight, double dt_s)
    : KnotResidual(dt_s), limits_(limits), sqrt_weight_(std::sqrt(weight)) {}

bool MpccKnotLimitResidual::EvaluateKnot(const MpccKnot& knot, double* r,
                                         StateJacobianMap* d) const {
  LimitVector(knot.v.head<3>(), limits_.max_speed_mps, limits_, sqrt_weight_, 0, 4, r, d);
  LimitVector(knot.a.head<3>(), limits_.max_acceleration_mps2, limits_, sqrt_weight_, 3, 8, r, d);
  const LimitValue l = Limit(limits_.quadratic, knot.v[3], limits_.min_progress_rate,
                             limits_.max_progress_rate, sqrt_weight_);
  r[6] = l.residual;
  if (d != nullptr) (*d)(6, 7) = l.derivative;
  return true;
}

MpccJerkLimitResidual::MpccJerkLimitResidual(const MpccLimits& limits, double weight, double dt_s)
    : limits_(limits), sqrt_weight_(std::sqrt(weight)), jerk_weights_(JerkWeights(dt_s)) {}

bool MpccJerkLimitResidual::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  using Point = Eigen::Map<const Eigen::Vector4d>;
  const Eigen::Vector3d jerk =
      IntervalJerk(jerk_weights_, Point(parameters[0]), Point(parameters[1]), Point(parameters[2]),
                   Point(parameters[3]));
  JerkJacobian d_jerk;
  EvaluateAtJerk(jerk, residuals, jacobians != nullptr ? &d_jerk : nullptr);
  if (jacobians == nullptr) return true;
  for (int b = 0; b < 4; ++b) {
    if (jacobians[b] == nullptr) continue;
    Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>> j(jacobians[b]);
    j.setZero();
    j.leftCols<3>() = jerk_weights_[b] * d_jerk;
  }
  return true;
}

void MpccJerkLimitResidual::EvaluateAtJerk(const Eigen::Vector3d& jerk, double* residuals,
                                           JerkJacobian* d_jerk) const {
  if (d_jerk != nullptr) d_jerk->setZero();
  LimitVector(jerk, limits_.max_jerk_mps3, limits_, sqrt_weight_, 0, 0, residuals, d_jerk);
}

}  // namespace eva::internal
