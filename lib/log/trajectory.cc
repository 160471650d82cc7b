#include "eva/log/trajectory.h"

#include <cmath>

namespace eva {

double YawOf(const Eigen::Quaterniond& orientation) {
  const Eigen::Vector3d x_axis = orientation.normalized() * Eigen::Vector3d::UnitX();
  return std::atan2(x_axis.y(), x_axis.x());
}

Eigen::Quaterniond OrientationFromYaw(double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
}

}  // namespace eva
