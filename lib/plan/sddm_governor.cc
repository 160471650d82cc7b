#include "eva/plan/sddm_governor.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "eva/common/error.h"
#include "eva/plan/damped_error_bound.h"

namespace eva {

bool SddmOptions::IsValid(std::string* error) const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  std::string e;
  if (!metric.IsValid()) {
    e = "sddm: the metric's eigenvalues must be positive";
  } else if (!positive(position_gain) || !positive(damping) || !positive(governor_gain) ||
             !positive(gain_scale)) {
    e = "sddm: gains, damping and gain_scale must be positive";
  } else if (!positive(max_speed_mps) || !positive(max_range_m) || !positive(dt_s) ||
             !(std::isfinite(margin_m) && margin_m >= 0.0)) {
    e = "sddm: max_speed_mps, max_range_m and dt_s must be positive, margin_m non-negative";
  } else if (horizon < 1) {
    e = "sddm: the horizon must be at least one step";
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

SddmGovernor::SddmGovernor(const OccupancyGrid& known_map, const ReferenceTrajectory& reference,
                           const SddmOptions& options)
    : known_map_(&known_map), reference_(&reference), options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  index_.Rebuild(known_map);
}

double SddmGovernor::FarthestInside(double theta_s, const Eigen::Matrix3d& q, double energy) const {
  const auto& knots = reference_->knots();
  const double dt = reference_->dt_s();
  const Eigen::Vector3d governor = reference_->Position(theta_s);
  const auto inside = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - governor;
    return d.dot(q * d) <= energy;
  };
  double s = theta_s;
  for (size_t i = static_cast<size_t>(std::max(0.0, std::floor(theta_s / dt)));
       i + 1 < knots.size(); ++i) {
    const double s_end = static_cast<double>(i + 1) * dt;
    if (inside(knots[i + 1])) {
      s = s_end;
      continue;
    }
    // The segment leaves the ellipsoid: the larger root of
    // |a + tau w|_Q^2 = energy on it (the start is inside, so it is real).
    const Eigen::Vector3d start = reference_->Position(s);
    const Eigen::Vector3d w = (knots[i + 1] - knots[i]) / dt;  // m per reference second.
    const Eigen::Vector3d a = start - governor;
    const double alpha = w.dot(q * w), beta = a.dot(q * w), gamma = a.dot(q * a);
    if (alpha <= 0.0) break;
    const double tau =
        (-beta + std::sqrt(std::max(0.0, beta * beta - alpha * (gamma - energy)))) / alpha;
    return std::clamp(s + tau, s, s_end);
  }
  return std::max(s, theta_s);
}

SddmStep SddmGovernor::Evaluate(const Eigen::Vector3d& robot_m,
                                const Eigen::Vector3d& robot_velocity_mps, double theta_s,
                                int* points_checked) const {
  const DirectionalMetric& metric = options_.metric;
  const Eigen::Vector3d governor = reference_->Position(theta_s);
  const Eigen::Vector3d error = robot_m - governor;
  const Eigen::Matrix3d q = metric.Matrix(-error);  // Along robot -> governor.
  SddmStep step;
  step.eta_max = PeakEnergy(options_.kp(), options_.kd(), error, robot_velocity_mps, q);
  const ObstacleDistance distance =
      index_.Query(governor, q, metric.smallest_eigenvalue(), options_.max_range_m);
  if (points_checked != nullptr) *points_checked += distance.points_checked;
  step.q_distance_m = distance.q_distance_m;
  const double usable = std::max(
      0.0, distance.q_distance_m - std::sqrt(metric.largest_eigenvalue()) * options_.margin_m);
  step.energy_margin = usable * usable - step.eta_max;
  step.halted = !(step.energy_margin > 0.0);
  step.goal_theta_s = step.halted ? theta_s : FarthestInside(theta_s, q, step.energy_margin);
  return step;
}

double SddmGovernor::AdvanceGovernor(double theta_s, const SddmStep& step) const {
  if (step.halted || step.goal_theta_s <= theta_s) return theta_s;
  const Eigen::Vector3d governor = reference_->Position(theta_s);
  const double chord_m = (reference_->Position(step.goal_theta_s) - governor).norm();
  double remaining_m = std::min(options_.kg() * chord_m, options_.max_speed_mps) * options_.dt_s;
  // Walk along the reference by arc length, not past the goal, segment by
  // segment (the index advances, so the walk ends).
  const auto& knots = reference_->knots();
  const double dt = reference_->dt_s();
  double s = theta_s;
  for (size_t i = std::min(static_cast<size_t>(s / dt), knots.size() - 2);
       i + 1 < knots.size() && s < step.goal_theta_s; ++i) {
    const double s_end = std::min(static_cast<double>(i + 1) * dt, step.goal_theta_s);
    if (s_end <= s) continue;
    const double speed = (knots[i + 1] - knots[i]).norm() / dt;  // m per reference second.
    const double length_m = speed * (s_end - s);
    if (length_m >= remaining_m) return s + remaining_m / speed;
    remaining_m -= length_m;
    s = s_end;
  }
  return s;
}

LocalPlanSummary SddmGovernor::Solve(const MpccState& initial) {
  const auto started = std::chrono::steady_clock::now();
  const double kp = options_.kp(), kd = options_.kd(), dt = options_.dt_s;
  const DampedErrorTransition transition = TransitionAt(kp, kd, dt);
  const double half_voxel_m = known_map_->spec().resolution_m / 2.0;
  Eigen::Vector3d x = initial.position_m, v = initial.velocity_mps;
  double theta = std::clamp(initial.theta_s, 0.0, reference_->duration_s());
  horizon_.assign(static_cast<size_t>(options_.horizon) + 1, MpccKnotSample{});
  steps_.clear();
  int points = 0;
  for (int k = 0; k <= options_.horizon; ++k) {
    const SddmStep step = Evaluate(x, v, theta, &points);
    steps_.push_back(step);
    const Eigen::Vector3d governor = reference_->Position(theta);
    MpccKnotSample& knot = horizon_[static_cast<size_t>(k)];
    knot.t_s = k * dt;
    knot.position_m = x;
    knot.velocity_mps = v;
    knot.acceleration_mps2 = -kp * (x - governor) - kd * v;
    knot.jerk_mps3.setZero();
    knot.theta_s = theta;
    const ObstacleDistance clearance = index_.EuclideanQuery(x, options_.max_range_m);
    points += clearance.points_checked;
    knot.distance_m = clearance.euclidean_distance_m - half_voxel_m;
    if (k == options_.horizon) break;
    // The robot over the step, the governor held; then the governor moves.
    const Eigen::Vector3d e = x - governor;
    const Eigen::Vector3d e_end = transition.phi * e + transition.psi * v;
    const Eigen::Vector3d v_end = transition.phi_dot * e + transition.psi_dot * v;
    const Eigen::Vector3d a_end = -kp * e_end - kd * v_end;
    knot.jerk_mps3 = (a_end - knot.acceleration_mps2) / dt;
    const double next_theta = AdvanceGovernor(theta, step);
    knot.theta_rate = (next_theta - theta) / dt;
    x = governor + e_end;
    v = v_end;
    theta = next_theta;
  }
  horizon_.back().jerk_mps3 = horizon_[horizon_.size() - 2].jerk_mps3;
  horizon_.back().theta_rate = horizon_[horizon_.size() - 2].theta_rate;
  LocalPlanSummary summary;
  summary.iterations = options_.horizon;
  summary.evaluations = points;
  summary.status = LocalPlanStatus::kConverged;
  summary.message = steps_.front().halted ? "governor halted" : "governor moving";
  summary.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
  return summary;
}

double SddmGovernor::SetReference(const ReferenceTrajectory& reference, double /*theta_reached_s*/,
                                  const Eigen::Vector3d& progress_point_m) {
  reference_ = &reference;
  const auto& knots = reference.knots();
  double best_theta = 0.0, best = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    const Eigen::Vector3d w = knots[i + 1] - knots[i];
    const double w2 = w.squaredNorm();
    const double t =
        w2 > 0.0 ? std::clamp((progress_point_m - knots[i]).dot(w) / w2, 0.0, 1.0) : 0.0;
    const double d = (knots[i] + t * w - progress_point_m).squaredNorm();
    if (d < best) {
      best = d;
      best_theta = (static_cast<double>(i) + t) * reference.dt_s();
    }
  }
  return best_theta;
}

}  // namespace eva
