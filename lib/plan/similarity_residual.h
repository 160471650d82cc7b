// Similarity term J_s of the Low-level MPC (paper eq. Js): for one stage i,
//   r = sqrt(weight) (p_i - g_i)   (3 residuals, metres),
// so that |r|^2 = kappa_1 |p_i - g_i|^2. Parameter block: p_i (3).
// Analytic Jacobian: sqrt(weight) I.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

namespace eva::internal {

class SimilarityResidual {
 public:
  using Sizes = ceres::SizedCostFunction<3, 3>;  // As a Ceres cost: CeresCost<SimilarityResidual>.
  SimilarityResidual(const Eigen::Vector3d& guide_point_m, double weight);
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const;

 private:
  Eigen::Vector3d guide_point_m_;
  double sqrt_weight_;
};

}  // namespace eva::internal
