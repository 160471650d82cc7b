#include "eva/eval/flight_time_bound.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "eva/common/error.h"
#include "eva/map/esdf.h"
#include "eva/plan/reference_planner.h"

namespace eva {

namespace {

// Curvature at point i from the circle through points i - m, i, i + m.
double CurvatureAt(const std::vector<Eigen::Vector3d>& p, size_t i, int span) {
  const size_t m = static_cast<size_t>(span);
  if (i < m || i + m >= p.size()) return 0.0;
  const Eigen::Vector3d a = p[i] - p[i - m], b = p[i + m] - p[i], c = p[i + m] - p[i - m];
  const double denominator = a.norm() * b.norm() * c.norm();
  return denominator > 1e-12 ? 2.0 * a.cross(b).norm() / denominator : 0.0;
}

}  // namespace

double MinimumTimeAlongPath(const std::vector<Eigen::Vector3d>& path_m,
                            const PathTimeLimits& limits) {
  if (path_m.size() < 2) throw Error("minimum time: a path needs two points");
  const double v = limits.max_speed_mps, a = limits.max_acceleration_mps2;
  if (!(v > 0.0) || !(a > 0.0) || !(limits.end_speed_mps >= 0.0) || limits.span_points < 1) {
    throw Error("minimum time: limits must be positive");
  }
  const size_t n = path_m.size();
  // Per point: the speed and tangential acceleration limits along the
  // tangent, and the bound on the acceleration's norm.
  std::vector<double> speed_cap(n, v), tangential_cap(n, HUGE_VAL);
  const double total = limits.per_axis ? std::sqrt(3.0) * a : a;
  if (limits.per_axis) {
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d t =
          (path_m[std::min(i + 1, n - 1)] - path_m[i > 0 ? i - 1 : 0]).normalized();
      if (!t.allFinite() || t.norm() == 0.0) continue;
      speed_cap[i] = v / t.lpNorm<Eigen::Infinity>();
      tangential_cap[i] = a * t.lpNorm<1>();
    }
  }
  std::vector<double> kappa(n), ds(n - 1), x(n);  // x = speed^2.
  for (size_t i = 0; i < n; ++i) {
    kappa[i] = CurvatureAt(path_m, i, limits.span_points);
    const double vi = speed_cap[i];
    x[i] = kappa[i] > 0.0 ? std::min(vi * vi, total / kappa[i]) : vi * vi;
  }
  for (size_t i = 0; i + 1 < n; ++i) ds[i] = (path_m[i + 1] - path_m[i]).norm();
  // The tangential acceleration left at point i with speed^2 xi.
  const auto tangential = [&](size_t i, double xi) {
    return std::min(tangential_cap[i],
                    std::sqrt(std::max(0.0, total * total - kappa[i] * kappa[i] * xi * xi)));
  };
  x[0] = 0.0;
  for (size_t i = 0; i + 1 < n; ++i) {
    x[i + 1] = std::min(x[i + 1], x[i] + 2.0 * ds[i] * tangential(i, x[i]));
  }
  x[n - 1] = std::min(x[n - 1], limits.end_speed_mps * limits.end_speed_mps);
  for (size_t i = n - 1; i > 0; --i) {
    x[i - 1] = std::min(x[i - 1], x[i] + 2.0 * ds[i - 1] * tangential(i, x[i]));
  }
  double time_s = 0.0;
  for (size_t i = 0; i + 1 < n; ++i) {
    if (ds[i] == 0.0) continue;
    const double speed_sum = std::sqrt(x[i]) + std::sqrt(x[i + 1]);
    if (!(speed_sum > 0.0)) return std::numeric_limits<double>::infinity();
    time_s += 2.0 * ds[i] / speed_sum;  // Constant acceleration over the step.
  }
  return time_s;
}

namespace {

// The reference options the bound plans with: the whole way, optimal A*.
ReferencePlannerOptions BoundReferenceOptions(const FlightOptions& options) {
  ReferencePlannerOptions reference = options.reference;
  reference.local_range_m = 0.0;
  reference.astar.heuristic_weight = 1.0;
  return reference;
}

}  // namespace

Esdf MissionEsdf(const OccupancyGrid& true_map, const FlightOptions& options) {
  OccupancyGrid inflated = true_map;
  inflated.Inflate(options.sensing.inflation_radius_m);
  return Esdf::Compute(inflated);
}

MissionSearch SearchMission(const Esdf& mission_esdf, const Eigen::Vector3d& start_m,
                            const Eigen::Vector3d& goal_m, const FlightOptions& options) {
  MissionSearch search;
  AStarSearch astar(mission_esdf, BoundReferenceOptions(options).astar);
  search.astar = astar.Find(start_m, goal_m, &search.cells);
  return search;
}

MissionTimeBound BoundAlongSearch(const Esdf& mission_esdf, const MissionSearch& search,
                                  const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                                  const FlightOptions& all_options) {
  const FlightOptions options = MissionTimeBoundOptions(all_options);
  MissionTimeBound bound;
  ReferencePlan plan;
  plan.astar = search.astar;
  plan.cells = search.cells;
  PlanFromSearch(mission_esdf, BoundReferenceOptions(options), start_m, goal_m, &plan);
  if (!plan.ok()) {
    bound.message = "no reference on the true map: " + plan.astar.message;
    return bound;
  }
  // The flight ends within the goal tolerance: drop the reference's end there.
  std::vector<Eigen::Vector3d> path = plan.reference.knots();
  while (path.size() > 2 && (path[path.size() - 2] - goal_m).norm() <= options.goal_tolerance_m) {
    path.pop_back();
  }
  for (size_t i = 1; i < path.size(); ++i) bound.path_length_m += (path[i] - path[i - 1]).norm();
  PathTimeLimits limits;
  limits.max_speed_mps = options.mpcc.max_speed_mps;
  limits.max_acceleration_mps2 = options.mpcc.max_acceleration_mps2;
  limits.per_axis = options.mpcc.per_axis_limits;
  limits.end_speed_mps = options.goal_max_speed_mps;
  bound.time_s = MinimumTimeAlongPath(path, limits);
  bound.ok = std::isfinite(bound.time_s);
  if (!bound.ok) bound.message = "the reference cannot be flown within the limits";
  return bound;
}

MissionTimeBound ComputeMissionTimeBound(const OccupancyGrid& true_map,
                                         const Eigen::Vector3d& start_m,
                                         const Eigen::Vector3d& goal_m,
                                         const FlightOptions& options) {
  const Esdf esdf = MissionEsdf(true_map, options);
  return BoundAlongSearch(esdf, SearchMission(esdf, start_m, goal_m, options), start_m, goal_m,
                          options);
}

FlightOptions MissionSearchOptions(const FlightOptions& options) {
  FlightOptions search;
  search.sensing.inflation_radius_m = options.sensing.inflation_radius_m;
  search.reference.astar = BoundReferenceOptions(options).astar;
  return search;
}

FlightOptions MissionTimeBoundOptions(const FlightOptions& options) {
  FlightOptions bound;
  bound.sensing.inflation_radius_m = options.sensing.inflation_radius_m;
  bound.reference = options.reference;
  bound.mpcc.max_speed_mps = options.mpcc.max_speed_mps;
  bound.mpcc.max_acceleration_mps2 = options.mpcc.max_acceleration_mps2;
  bound.mpcc.per_axis_limits = options.mpcc.per_axis_limits;
  bound.goal_max_speed_mps = options.goal_max_speed_mps;
  bound.goal_tolerance_m = options.goal_tolerance_m;
  return bound;
}

}  // namespace eva
