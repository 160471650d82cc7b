#include "smoothness_residual.h"

#include <Eigen/Core>
#include <cmath>

namespace eva::internal {

SmoothnessResidual::SmoothnessResidual(double dt_s, double weight)
    : scale_(std::sqrt(weight) / dt_s) {}

bool SmoothnessResidual::Evaluate(double const* const* parameters, double* residuals,
                                  double** jacobians) const {
  const Eigen::Map<const Eigen::Vector3d> before(parameters[0]), at(parameters[1]),
      after(parameters[2]);
  Eigen::Map<Eigen::Vector3d> r(residuals);
  r = scale_ * (after - 2.0 * at + before);
  if (jacobians != nullptr) {
    const double coefficient[3] = {1.0, -2.0, 1.0};
    for (int b = 0; b < 3; ++b) {
      if (jacobians[b] == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> j(jacobians[b]);
      j = scale_ * coefficient[b] * Eigen::Matrix3d::Identity();
    }
  }
  return true;
}

}  // namespace eva::internal
