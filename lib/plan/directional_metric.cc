#include "eva/plan/directional_metric.h"

#include <Eigen/Dense>
#include <cmath>

namespace eva {

Eigen::Matrix3d DirectionalMetric::Matrix(const Eigen::Vector3d& direction) const {
  const double n2 = direction.squaredNorm();
  if (!(n2 > min_direction_norm * min_direction_norm)) return along * Eigen::Matrix3d::Identity();
  return across * Eigen::Matrix3d::Identity() +
         (along - across) * (direction * direction.transpose()) / n2;
}

bool DirectionalMetric::IsValid() const {
  return std::isfinite(along) && std::isfinite(across) && along > 0.0 && across > 0.0 &&
         std::isfinite(min_direction_norm) && min_direction_norm > 0.0;
}

}  // namespace eva
