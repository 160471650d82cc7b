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
