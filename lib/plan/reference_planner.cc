#include "eva/plan/reference_planner.h"

#include <chrono>
#include <cmath>

#include "eva/common/error.h"
#include "eva/map/polyline_clearance.h"

namespace eva {

bool ReferencePlannerOptions::IsValid(std::string* error) const {
  if (!astar.IsValid(error) || !mpc.IsValid(error)) return false;
  std::string e;
  if (!(reference_speed_mps > 0.0) || !std::isfinite(reference_speed_mps)) {
    e = "reference speed must be positive";
  } else if (!(local_range_m >= 0.0) || !std::isfinite(local_range_m)) {
    e = "local range must be zero or positive";
  } else if (!(route_lateral_acceleration_mps2 >= 0.0) ||
             !std::isfinite(route_lateral_acceleration_mps2)) {
    e = "route lateral acceleration must be zero or positive";
  } else if (!std::isfinite(reference_clearance_m)) {
    e = "reference clearance must be finite";
  } else if (!(collision_weight_growth > 1.0) || !std::isfinite(collision_weight_growth)) {
    e = "collision weight growth must exceed 1";
  } else if (max_clearance_retries < 0) {
    e = "clearance retries must be zero or positive";
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

namespace {

const ReferencePlannerOptions& Validated(const ReferencePlannerOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  return options;
}

// The Low-level MPC on plan->guide, with the clearance re-solves.
void Smooth(const Esdf& esdf, const ReferencePlannerOptions& options, ReferencePlan* plan_out) {
  ReferencePlan& plan = *plan_out;
  const EsdfInterpolator interp(esdf, options.interpolation);
  const double step = 0.25 * esdf.spec().resolution_m;
  plan.guide_min_clearance_m = MinimumClearance(interp, plan.guide.points, step).min_distance_m;
  // No reference can be required to keep more clearance than its own guide
  // (a start close to an obstacle, for instance the vehicle in flight).
  const double required = std::min(options.reference_clearance_m, plan.guide_min_clearance_m);
  LowLevelMpcOptions mpc = options.mpc;
  std::vector<Eigen::Vector3d> initial = plan.guide.points;
  while (true) {
    LowLevelMpcSummary summary;
    plan.reference = SolveLowLevelMpc(interp, plan.guide.points, mpc, &summary, &initial);
    const double solve_ms = plan.mpc.solve_ms + summary.solve_ms;
    const int iterations = plan.mpc.iterations + summary.iterations;
    plan.mpc = summary;
    plan.mpc.solve_ms = solve_ms;  // Over all solves.
    plan.mpc.iterations = iterations;
    plan.reference_min_clearance_m =
        MinimumClearance(interp, plan.reference.knots(), step).min_distance_m;
    plan.clearance_reached = plan.reference_min_clearance_m >= required;
    if (plan.clearance_reached || plan.clearance_retries >= options.max_clearance_retries) break;
    ++plan.clearance_retries;
    mpc.collision_weight *= options.collision_weight_growth;
    initial = plan.reference.knots();
  }
}

// The layers after A*: PlanFromSearch without validating the options.
void CompleteFromSearch(const Esdf& esdf, const ReferencePlannerOptions& options,
                        const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                        ReferencePlan* plan) {
  if (!plan->astar.ok()) return;
  GuidePathOptions guide_options;
  guide_options.spacing_m = options.reference_speed_mps * options.mpc.dt_s;
  guide_options.repeat_vertices = options.repeat_guide_vertices;
  plan->guide = MakeGuidePath(esdf, plan->cells, start_m, goal_m, options.astar, guide_options);
  if (options.local_range_m > 0.0) {
    auto& points = plan->guide.points;
    for (size_t i = 1; i < points.size(); ++i) {
      if ((points[i] - start_m).head<2>().cwiseAbs().maxCoeff() > options.local_range_m) {
        points.resize(i + 1);
        break;
      }
    }
  }
  Smooth(esdf, options, plan);
}

}  // namespace

ReferencePlanner::ReferencePlanner(const Esdf& esdf, const ReferencePlannerOptions& options)
    : esdf_(&esdf), options_(Validated(options)), search_(esdf, options.astar) {}

ReferencePlan ReferencePlanner::Plan(const Eigen::Vector3d& start_m,
                                     const Eigen::Vector3d& goal_m) {
  const auto t0 = std::chrono::steady_clock::now();
  ReferencePlan plan;
  plan.astar = search_.Find(start_m, goal_m, &plan.cells);
  CompleteFromSearch(*esdf_, options_, start_m, goal_m, &plan);
  plan.total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

ReferencePlan ReferencePlanner::PlanAlongRoute(const Eigen::Vector3d& start_m, const Route& route,
                                               double from_m) {
  const auto t0 = std::chrono::steady_clock::now();
  ReferencePlan plan;
  RouteGuideOptions guide_options;
  guide_options.spacing_m = options_.reference_speed_mps * options_.mpc.dt_s;
  guide_options.dt_s = options_.mpc.dt_s;
  guide_options.length_m = options_.local_range_m;
  guide_options.lateral_acceleration_mps2 = options_.route_lateral_acceleration_mps2;
  plan.guide = MakeRouteGuide(&search_, *esdf_, route, start_m, from_m, options_.astar,
                              guide_options, &plan.route);
  plan.astar = plan.route.astar;
  if (plan.astar.ok()) Smooth(*esdf_, options_, &plan);
  plan.total_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

void PlanFromSearch(const Esdf& esdf, const ReferencePlannerOptions& options,
                    const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                    ReferencePlan* plan) {
  CompleteFromSearch(esdf, Validated(options), start_m, goal_m, plan);
}

ReferencePlan PlanReference(const Esdf& esdf, const Eigen::Vector3d& start_m,
                            const Eigen::Vector3d& goal_m, const ReferencePlannerOptions& options) {
  ReferencePlanner planner(esdf, options);
  return planner.Plan(start_m, goal_m);
}

}  // namespace eva
