// Smoothness term J_u of the Low-level MPC (paper eq. Ju) for one pair of
// consecutive inputs. The Low-level MPC optimizes the positions p_i rather
// than the velocity inputs u_i = (p_i - p_{i-1}) / dt: the map is a bijection
// for a fixed p_0, so the solution space is exactly the paper's, and every
// term becomes local in the p_i (a banded Jacobian instead of a dense
// lower-triangular one). Then
//   u_{i+1} - u_i = (p_{i+1} - 2 p_i + p_{i-1}) / dt,
//   r = sqrt(weight) (p_{i+1} - 2 p_i + p_{i-1}) / dt   (3 residuals, m/s),
// so that |r|^2 = kappa_3 |u_{i+1} - u_i|^2. Parameter blocks: p_{i-1}, p_i,
// p_{i+1} (3 each). Analytic Jacobians: sqrt(weight) / dt (I, -2 I, I).
#pragma once

#include <ceres/sized_cost_function.h>

namespace eva::internal {

class SmoothnessResidual {
 public:
  using Sizes =
      ceres::SizedCostFunction<3, 3, 3, 3>;  // As a Ceres cost: CeresCost<SmoothnessResidual>.
  SmoothnessResidual(double dt_s, double weight);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const;

 private:
  double scale_;  // sqrt(weight) / dt.
};

}  // namespace eva::internal
