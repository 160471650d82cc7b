#include "collision_residual.h"

#include <cmath>

#include "collision_hinge.h"

namespace eva::internal {

CollisionResidual::CollisionResidual(const EsdfInterpolator* esdf, double threshold_m,
                                     double weight)
    : esdf_(esdf), threshold_m_(threshold_m), sqrt_weight_(std::sqrt(weight)) {}

bool CollisionResidual::Evaluate(double const* const* parameters, double* residuals,
                                 double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> p(parameters[0]);
  // The gradient only where it is asked for and the hinge is active (zero
  // elsewhere, as its derivative is); the value is the same either way.
  const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
  return EvaluateSample(esdf_->Evaluate(p, QueryLimitM(want_jacobian)), residuals, jacobians);
}

bool CollisionResidual::EvaluateSample(const DistanceSample& s, double* residuals,
                                       double** jacobians) const {
  const HingeValue h = CollisionHinge(s.distance_m, threshold_m_);
  residuals[0] = sqrt_weight_ * h.residual;
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::RowVector3d> j(jacobians[0]);
    j = sqrt_weight_ * h.derivative * s.gradient.transpose();
  }
  return true;
}

}  // namespace eva::internal
