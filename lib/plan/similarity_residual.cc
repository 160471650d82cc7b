#include "similarity_residual.h"

#include <cmath>

namespace eva::internal {

SimilarityResidual::SimilarityResidual(const Eigen::Vector3d& guide_point_m, double weight)
    : guide_point_m_(guide_point_m), sqrt_weight_(std::sqrt(weight)) {}

bool SimilarityResidual::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> p(parameters[0]);
  Eigen::Map<Eigen::Vector3d> r(residuals);
  r = sqrt_weight_ * (p - guide_point_m_);
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> j(jacobians[0]);
    j = sqrt_weight_ * Eigen::Matrix3d::Identity();
  }
  return true;
}

}  // namespace eva::internal
