// Collision term J_c of the Low-level MPC (paper eqs. Jc, Fc): for one stage i,
//   r = sqrt(weight) max(0, c_thr - c(p_i))   (1 residual, metres),
// so that r^2 = kappa_2 F_c(c(p_i)), with c the interpolated ESDF. Parameter
// block: p_i (3). Analytic Jacobian: -sqrt(weight) grad c(p_i) where the hinge
// is active, 0 elsewhere. Outside the grid the ESDF's projection policy holds
// (see esdf_interpolator.h). Holds a pointer: the interpolator must outlive it.
#pragma once

#include <ceres/sized_cost_function.h>

#include <cmath>

#include "eva/map/esdf_interpolator.h"

namespace eva::internal {

class CollisionResidual {
 public:
  using Sizes = ceres::SizedCostFunction<1, 3>;  // As a Ceres cost: CeresCost<CollisionResidual>.
  CollisionResidual(const EsdfInterpolator* esdf, double threshold_m, double weight);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const;

  // Evaluate's result from the field's sample at p_i, queried with
  // derivatives below QueryLimitM(Jacobian wanted): for an evaluator that
  // queries the field at every stage at once.
  double QueryLimitM(bool jacobian) const { return jacobian ? threshold_m_ : -HUGE_VAL; }
  bool EvaluateSample(const DistanceSample& sample, double* residuals, double** jacobians) const;
  const EsdfInterpolator& field() const { return *esdf_; }

 private:
  const EsdfInterpolator* esdf_;
  double threshold_m_;
  double sqrt_weight_;
};

}  // namespace eva::internal
