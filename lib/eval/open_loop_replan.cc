#include "eva/eval/open_loop_replan.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "eva/common/error.h"
#include "eva/map/esdf_interpolator.h"
#include "eva/path/astar.h"
#include "eva/plan/reference_planner.h"
#include "eva/sim/map_window.h"
#include "eva/sim/sensing.h"

namespace eva {

Route LoggedRoute(const Trajectory& log) {
  std::vector<Eigen::Vector3d> points;
  points.reserve(log.size());
  for (const auto& s : log.samples) points.push_back(s.position_m);
  try {
    return Route(points);
  } catch (const Error& e) {
    throw Error("the log as a route: " + std::string(e.what()));
  }
}

int SamplesOutsideMap(const GridSpec& map, const Trajectory& log) {
  int outside = 0;
  for (const auto& s : log.samples) outside += !map.Contains(s.position_m);
  return outside;
}

namespace {

// The log's position and velocity at time t (linear between samples); false
// outside its span.
bool LogAt(const Trajectory& log, double t, Eigen::Vector3d* p, Eigen::Vector3d* v) {
  const auto& s = log.samples;
  if (s.empty() || t < s.front().t_s || t > s.back().t_s) return false;
  const auto hi = std::lower_bound(s.begin(), s.end(), t,
                                   [](const TrajectorySample& a, double x) { return a.t_s < x; });
  if (hi == s.begin()) {
    *p = hi->position_m;
    *v = hi->velocity_mps;
    return true;
  }
  const auto lo = hi - 1;
  const double f = (t - lo->t_s) / (hi->t_s - lo->t_s);
  *p = (1 - f) * lo->position_m + f * hi->position_m;
  *v = (1 - f) * lo->velocity_mps + f * hi->velocity_mps;
  return true;
}

}  // namespace

std::vector<OpenLoopSample> ReplanOpenLoop(const OccupancyGrid& true_map, const Trajectory& log,
                                           const OpenLoopOptions& options) {
  return ReplanOpenLoop(
      std::make_shared<const SparseOccupancy>(SparseOccupancy::FromGrid(true_map)), log, options);
}

std::vector<OpenLoopSample> ReplanOpenLoop(std::shared_ptr<const SparseOccupancy> true_map,
                                           const Trajectory& log, const OpenLoopOptions& options) {
  std::string error;
  if (options.every < 1) throw Error("replan: --every must be at least 1");
  if (!options.planner.IsValid(&error)) throw Error(error);
  if (log.size() < 2) throw Error("replan: the log has fewer than two samples");
  const GridSpec& spec = true_map->spec();
  const int outside = SamplesOutsideMap(spec, log);
  if (!spec.Contains(log.samples.front().position_m) ||
      !spec.Contains(log.samples.back().position_m)) {
    throw Error("replan: the log lies outside the map (" + std::to_string(outside) + " of " +
                std::to_string(log.size()) + " samples outside the map's box " + spec.DimsString() +
                " voxels from (" + std::to_string(spec.origin_m.x()) + ", " +
                std::to_string(spec.origin_m.y()) + ", " + std::to_string(spec.origin_m.z()) +
                ")); its start and end must be inside");
  }
  // The planner knows the whole map (full sensing) in the window a flight
  // along the log would hold, moved with the log.
  const FlightOptions& planner_options = options.planner;
  const GridSpec first_window = FlightWindow(spec, log.samples.front().position_m, planner_options);
  if (first_window != spec && !(planner_options.reference.local_range_m > 0.0)) {
    throw Error("replan: a map of " + spec.DimsString() +
                " voxels is replanned in a window, which needs a local reference "
                "(reference.local_range_m above 0)");
  }
  SensingOptions full = planner_options.sensing;
  full.mode = SensingMode::kFull;
  Sensor known(true_map, first_window, full);
  TrueFieldWindow true_window(true_map, first_window, full.esdf_update_radius_m);
  const Esdf& esdf = known.known_esdf();
  const EsdfInterpolator field(esdf, planner_options.reference.interpolation);
  const EsdfInterpolator truth(true_window.field());
  ReferencePlanner planner(esdf, planner_options.reference);
  const Eigen::Vector3d goal = log.samples.back().position_m;
  std::optional<Route> route;
  if (options.along_route) route.emplace(LoggedRoute(log));
  const double dt = options.planner.mpcc.dt_s;
  std::vector<OpenLoopSample> out;
  for (size_t i = 0; i < log.size(); i += static_cast<size_t>(options.every)) {
    const TrajectorySample& s = log.samples[i];
    if (s.t_s + dt > log.samples.back().t_s) break;
    OpenLoopSample o;
    o.t_s = s.t_s;
    o.log_index = static_cast<int>(i);
    Eigen::Vector3d from = s.position_m;
    if (!spec.Contains(from)) {
      o.message = "outside the map";
      out.push_back(o);
      continue;
    }
    const Eigen::Vector3i offset =
        WindowFollowOffset(*true_map, esdf.spec(), from, planner_options);
    known.ShiftWindow(offset);
    true_window.Shift(offset);
    if (!IsTraversable(esdf, esdf.spec().VoxelOf(from), options.planner.reference.astar)) {
      const auto nearest = NearestTraversable(esdf, from, options.planner.reference.astar,
                                              options.planner.start_search_radius_m);
      if (nearest) from = *nearest;
    }
    ReferencePlan plan =
        route ? planner.PlanAlongRoute(from, *route, route->InputArcLength(i))
              : planner.Plan(from, true_window.windowed()
                                       ? WindowSearchGoal(spec, esdf.spec(), esdf, from, goal,
                                                          planner_options)
                                       : goal);
    if (!plan.ok()) {
      o.message = plan.astar.message;
      out.push_back(o);
      continue;
    }
    o.ok = true;
    HighLevelMpcc mpcc(field, plan.reference, options.planner.mpcc);
    MpccState state;
    state.position_m = s.position_m;
    state.velocity_mps = s.velocity_mps;
    state.acceleration_mps2 = s.acceleration_mps2;
    state.theta_rate = std::min(plan.reference.ProgressRate(0.0, s.velocity_mps),
                                options.planner.mpcc.max_progress_rate);
    o.solve_ms = mpcc.Solve(state).solve_ms;
    o.horizon = mpcc.Horizon();
    double squares = 0.0, speed_error = 0.0, planned_speed = 0.0, logged_speed = 0.0;
    o.planned_min_clearance_m = o.logged_min_clearance_m = 1e300;
    for (const MpccKnotSample& k : o.horizon) {
      Eigen::Vector3d p, v;
      if (!LogAt(log, s.t_s + k.t_s, &p, &v)) break;
      ++o.compared_knots;
      const double e = (k.position_m - p).norm();
      squares += e * e;
      o.position_max_m = std::max(o.position_max_m, e);
      speed_error += std::abs(k.velocity_mps.norm() - v.norm());
      planned_speed += k.velocity_mps.norm();
      logged_speed += v.norm();
      o.planned_min_clearance_m = std::min(o.planned_min_clearance_m, truth.Distance(k.position_m));
      o.logged_min_clearance_m = std::min(o.logged_min_clearance_m, truth.Distance(p));
    }
    if (o.compared_knots > 0) {
      const double n = o.compared_knots;
      o.position_rms_m = std::sqrt(squares / n);
      o.speed_error_mps = speed_error / n;
      o.planned_mean_speed_mps = planned_speed / n;
      o.logged_mean_speed_mps = logged_speed / n;
    }
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace eva
