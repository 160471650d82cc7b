#include "mpcc_residuals.h"

#include <cmath>

namespace eva::internal {

MpccTrackingResidual::MpccTrackingResidual(const ReferenceTrajectory* reference, double weight,
                                           double dt_s)
    : KnotResidual(dt_s), reference_(reference), sqrt_weight_(std::sqrt(weight)) {}

MpccProgressResidual::MpccProgressResidual(double target_rate, double weight, double dt_s,
                                           bool linear)
    : KnotResidual(dt_s),
      target_rate_(linear ? 0.0 : target_rate),
      factor_(linear ? -weight * dt_s : std::sqrt(weight)),
      linear_(linear) {}

MpccProgressRangeResidual::MpccProgressRangeResidual(const ProgressRange* range, double weight,
                                                     double dt_s)
    : KnotResidual(dt_s), range_(range), sqrt_weight_(std::sqrt(weight)) {}

MpccCollisionResidual::MpccCollisionResidual(const MemoizedField* esdf, double threshold_m,
                                             double weight, double dt_s, bool absolute_gate)
    : KnotResidual(dt_s),
      esdf_(esdf),
      threshold_m_(threshold_m),
      sqrt_weight_(std::sqrt(weight)),
      absolute_gate_(absolute_gate) {}

MpccEasaResidual::MpccEasaResidual(const MemoizedField* esdf, const EasaParameters& parameters,
                                   double weight, double dt_s)
    : KnotResidual(dt_s), esdf_(esdf), parameters_(parameters), sqrt_weight_(std::sqrt(weight)) {}

MpccKnotLimitResidual::MpccKnotLimitResidual(const MpccLimits& limits, double weight, double dt_s)
    : KnotResidual(dt_s), limits_(limits), sqrt_weight_(std::sqrt(weight)) {}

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

}  // namespace eva::internal
