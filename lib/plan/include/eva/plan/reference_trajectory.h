// ReferenceTrajectory rho(theta): the output of the Low-level MPC, the path the
// High-level MPCC tracks (paper Sec. IV-C).
//
// Knots p_0 .. p_M at theta_i = i dt, theta in [0, M dt] being time along the
// reference (seconds). Between knots the first-order model of the Low-level
// MPC moves at the constant input velocity u_i = (p_i - p_{i-1}) / dt, so the
// position is the piecewise-linear interpolation of the knots and the
// derivative is piecewise constant: this is the model's own trajectory, not an
// approximation of it. Outside [0, M dt] the position is clamped to the first
// or last knot and the derivative is zero.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace eva {

class ReferenceTrajectory {
 public:
  ReferenceTrajectory() = default;
  // At least one knot; dt_s > 0 (throws eva::Error otherwise).
  ReferenceTrajectory(std::vector<Eigen::Vector3d> knots_m, double dt_s);

  const std::vector<Eigen::Vector3d>& knots() const { return knots_; }
  double dt_s() const { return dt_s_; }
  double duration_s() const { return dt_s_ * (static_cast<double>(knots_.size()) - 1.0); }
  int horizon() const { return static_cast<int>(knots_.size()) - 1; }  // M.

  Eigen::Vector3d Position(double theta_s) const { return At(theta_s).position_m; }
  // d rho / d theta (m/s): the input of the segment containing theta (the
  // segment to the right at a knot, the last one at the end).
  Eigen::Vector3d Derivative(double theta_s) const { return At(theta_s).derivative_mps; }
  // Both with one segment lookup (a NaN theta gives the first knot and a
  // zero derivative).
  struct Point {
    Eigen::Vector3d position_m, derivative_mps;
  };
  // Inline: the MPCC's tracking term asks for it at every knot of every
  // evaluation.
  Point At(double theta_s) const {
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
  double LengthM() const;

  // The progress of the point of rho nearest to p_m (ties: the smallest
  // theta): where a state off the reference projects onto it.
  double Project(const Eigen::Vector3d& p_m) const;
  // The progress rate at which velocity_mps moves along rho at theta:
  // v . rho' / |rho'|^2, at least 0 (0 where rho' = 0).
  double ProgressRate(double theta_s, const Eigen::Vector3d& velocity_mps) const;

 private:
  std::vector<Eigen::Vector3d> knots_;
  double dt_s_ = 0.05;
};

}  // namespace eva
