// PlanReference: the first two layers of the paper's framework end to end,
// from a start and a goal to the reference trajectory rho(theta):
//   A* on the ESDF grid (astar.h) -> shortened, uniformly resampled guide
//   points (guide_path.h) at spacing = reference speed x dt -> Low-level MPC
//   (low_level_mpc.h).
// Reports each layer's summary and the clearance of the guide and of the
// reference, sampled every quarter voxel.
//
// The paper's Low-level MPC has only a soft collision term, so smoothing can
// cut a corner closer to an obstacle than the guide was. eva checks the
// reference against `reference_clearance_m` and, while it is closer, solves
// again from the last solution with the collision weight multiplied by
// `collision_weight_growth`, at most `max_clearance_retries` times; the summary
// says how many re-solves it took and whether the clearance was reached. When
// the guide itself comes closer than that (a start near an obstacle), the
// guide's clearance is the requirement.
#pragma once

#include <vector>

#include "eva/map/esdf.h"
#include "eva/map/esdf_interpolator.h"
#include "eva/path/astar.h"
#include "eva/path/guide_path.h"
#include "eva/path/route.h"
#include "eva/path/route_guide.h"
#include "eva/plan/low_level_mpc.h"
#include "eva/plan/reference_trajectory.h"

namespace eva {

struct ReferencePlannerOptions {
  AStarOptions astar;
  LowLevelMpcOptions mpc;
  double reference_speed_mps = 2.0;  // Guide spacing = speed x mpc.dt_s (0.1 m by default).
  // The released code's guide points (GuidePathOptions::repeat_vertices).
  bool repeat_guide_vertices = false;
  // Local reference: above 0, the guide ends at its first point outside the
  // box start +- local_range_m in x and y, as in the original planner (10 m),
  // which replans it every 2 s. 0 (default): the whole way to the goal.
  double local_range_m = 0.0;
  // Along a route (PlanAlongRoute): the reference slows where the route
  // turns, to at most sqrt(a R) for a turn of radius R (route_guide.h), so
  // that the flight follows the turns of a logged flight instead of cutting
  // them. The MPCC's progress target is twice the reference's speed
  // (max_progress_rate 2), so the flight turns at about 4 a = 3 m/s^2, half
  // its acceleration limit (docs/design.md, "Routes"). 0: the reference speed
  // everywhere.
  double route_lateral_acceleration_mps2 = 0.75;
  // Required ESDF along the reference. A* keeps 0.3 m at voxel centres; in a
  // passage just wide enough for that, no path keeps more than about 0.3 m
  // minus half a voxel diagonal between the centres, hence 0.2 m.
  double reference_clearance_m = 0.2;
  double collision_weight_growth = 2.0;
  int max_clearance_retries = 3;
  Interpolation interpolation = Interpolation::kTricubic;

  bool IsValid(std::string* error) const;
};

struct ReferencePlan {
  AStarSummary astar;
  std::vector<Eigen::Vector3i> cells;  // The A* voxel path.
  GuidePath guide;
  LowLevelMpcSummary mpc;
  ReferenceTrajectory reference;  // Empty unless astar.ok().
  double guide_min_clearance_m = 0.0;
  double reference_min_clearance_m = 0.0;
  RouteGuideSummary route;         // PlanAlongRoute: the repairs of the route.
  int clearance_retries = 0;       // Re-solves with a heavier collision weight.
  bool clearance_reached = false;  // reference_min_clearance_m >= the requirement.
  double total_ms = 0.0;

  bool ok() const { return astar.ok(); }
};

// Plans references on one map, keeping the A* buffers between plans (see
// AStarSearch). Holds a reference to the Esdf, which must outlive it. Throws
// eva::Error for invalid options; a failed search is reported in plan.astar,
// not thrown.
class ReferencePlanner {
 public:
  ReferencePlanner(const Esdf& esdf, const ReferencePlannerOptions& options);
  ReferencePlan Plan(const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m);
  // The reference along a route instead of an A* path to a goal: the guide
  // from start_m along `route` from arc length from_m (route_guide.h), for
  // local_range_m of arc length (a loop can stay inside the local box), or to
  // the route's end when local_range_m is 0. plan.astar reports the repairs'
  // searches (kSuccess with no expansion when the route needed none).
  ReferencePlan PlanAlongRoute(const Eigen::Vector3d& start_m, const Route& route, double from_m);

 private:
  const Esdf* esdf_;
  ReferencePlannerOptions options_;
  AStarSearch search_;
};

// The layers after A* (what Plan does with its search): from plan->astar and
// plan->cells, found on `esdf` with options.astar from start_m to goal_m,
// fills the guide, the reference and their clearances (nothing when the
// search failed). For a search made once and shared by several options.
// Throws eva::Error for invalid options, as ReferencePlanner.
void PlanFromSearch(const Esdf& esdf, const ReferencePlannerOptions& options,
                    const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                    ReferencePlan* plan);

// One plan with a fresh ReferencePlanner.
ReferencePlan PlanReference(const Esdf& esdf, const Eigen::Vector3d& start_m,
                            const Eigen::Vector3d& goal_m, const ReferencePlannerOptions& options);

}  // namespace eva
