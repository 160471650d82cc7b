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

Eigen::Vector3d ReferenceTrajectory::Position(double theta_s) const {
  if (knots_.size() == 1 || !(theta_s > 0.0)) return knots_.front();
  if (theta_s >= duration_s()) return knots_.back();
  const double u = theta_s / dt_s_;
  const size_t i = std::min(static_cast<size_t>(u), knots_.size() - 2);
  const double t = u - static_cast<double>(i);
  return knots_[i] + t * (knots_[i + 1] - knots_[i]);
}

Eigen::Vector3d ReferenceTrajectory::Derivative(double theta_s) const {
  if (knots_.size() == 1 || theta_s < 0.0 || theta_s > duration_s()) return Eigen::Vector3d::Zero();
  const size_t i = std::min(static_cast<size_t>(theta_s / dt_s_), knots_.size() - 2);
  return (knots_[i + 1] - knots_[i]) / dt_s_;
}

double ReferenceTrajectory::LengthM() const {
  double length = 0.0;
  for (size_t i = 1; i < knots_.size(); ++i) length += (knots_[i] - knots_[i - 1]).norm();
  return length;
}

}  // namespace eva
