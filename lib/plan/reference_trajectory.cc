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

double ReferenceTrajectory::Project(const Eigen::Vector3d& p_m) const {
  double best_theta = 0.0, best = (knots_.front() - p_m).squaredNorm();
  for (size_t i = 0; i + 1 < knots_.size(); ++i) {
    const Eigen::Vector3d d = knots_[i + 1] - knots_[i];
    const double l2 = d.squaredNorm();
    const double t = l2 > 0.0 ? std::clamp((p_m - knots_[i]).dot(d) / l2, 0.0, 1.0) : 0.0;
    const double e = (knots_[i] + t * d - p_m).squaredNorm();
    if (e < best) {
      best = e;
      best_theta = (static_cast<double>(i) + t) * dt_s_;
    }
  }
  return best_theta;
}

double ReferenceTrajectory::ProgressRate(double theta_s,
                                         const Eigen::Vector3d& velocity_mps) const {
  const Eigen::Vector3d tangent = Derivative(theta_s);
  const double t2 = tangent.squaredNorm();
  return t2 > 1e-12 ? std::max(0.0, velocity_mps.dot(tangent) / t2) : 0.0;
}

double ReferenceTrajectory::LengthM() const {
  double length = 0.0;
  for (size_t i = 1; i < knots_.size(); ++i) length += (knots_[i] - knots_[i - 1]).norm();
  return length;
}

}  // namespace eva
