#include "eva/plan/reference_trajectory.h"

#include <algorithm>
#include <cmath>

#include "eva/common/error.h"

namespace eva {

ReferenceTrajectory::ReferenceTrajectory(std::vector<Eigen::Vector3d> knots_m, double dt_s)
    : knots_(std::move(knots_m)), dt_s_(dt_s) {
  if (knots_.empty()) throw Error("reference trajectory: no knots");
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw Error("reference trajectory: dt must be positive");
}

ReferenceTrajectory::Point ReferenceTrajectory::At(double theta_s) const {
  Point point{knots_.front(), Eigen::Vector3d::Zero()};
  if (knots_.size() == 1 || !(theta_s >= 0.0 && theta_s <= duration_s())) {
    if (theta_s > duration_s()) point.position_m = knots_.back();
    return point;
  }
  const double u = theta_s / dt_s_;
  const size_t i = std::min(static_cast<size_t>(u), knots_.size() - 2);
  const Eigen::Vector3d step = knots_[i + 1] - knots_[i];
  point.derivative_mps = step / dt_s_;
  if (theta_s == duration_s()) {
    point.position_m = knots_.back();  // Exactly, not by interpolation.
  } else if (theta_s > 0.0) {
    point.position_m = knots_[i] + (u - static_cast<double>(i)) * step;
  }
  return point;
}

double ReferenceTrajectory::LengthM() const {
  double length = 0.0;
  for (size_t i = 1; i < knots_.size(); ++i) length += (knots_[i] - knots_[i - 1]).norm();
  return length;
}

}  // namespace eva
