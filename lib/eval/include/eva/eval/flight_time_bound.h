// Physical lower bounds on flight time, to report a flight's time as a ratio
// T / T_lb >= 1 (the paper's benchmark compares flight times only).
//
// MinimumTimeAlongPath: the time-optimal parameterization of a path under a
// speed limit |v| <= v_max and an acceleration limit |a| <= a_max (norms, as
// the MPCC's default limits), from rest to at most end_speed at the end. In
// arc length s with speed u, a = u' u t + kappa u^2 n, so u^2 <= a_max /
// kappa and |u u'| <= sqrt(a_max^2 - kappa^2 u^4): the classic phase-plane
// forward and backward passes on x = u^2 (TOPP by numerical integration),
// on the path's own points. Jerk is dropped (a relaxation, so the bound
// stays a lower bound); curvature is measured over a span of span_points
// points on each side (a smoothed curvature, never larger than the
// polyline's corner curvature concentrated at its points). On a straight
// line from rest to rest it is D / v + v / a (D >= v^2 / a) or 2 sqrt(D /
// a), exactly.
//
// MissionTimeBound: that bound along the reference eva plans on the whole
// true map (A* with weight 1, no local crop, the Low-level MPC), shortened by
// the goal tolerance and ending at the goal's speed limit: the fastest the
// planned path can be flown. It bounds flights along that path; a flight
// with range sensing follows other references and may, in principle, be
// shorter.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "eva/map/esdf.h"
#include "eva/map/occupancy_grid.h"
#include "eva/path/astar.h"
#include "eva/sim/flight.h"

namespace eva {

struct PathTimeLimits {
  double max_speed_mps = 3.0;
  double max_acceleration_mps2 = 6.0;
  double end_speed_mps = 0.0;  // Infinity: no end condition.
  int span_points = 3;
  // The limits per axis (|v_k| <= v_max, |a_k| <= a_max) instead of on the
  // norms: along the unit tangent t the speed is at most v_max / |t|_inf and
  // the tangential acceleration at most a_max |t|_1, the acceleration's norm
  // at most sqrt(3) a_max (each a bound the per-axis box implies).
  bool per_axis = false;
};

// `path_m`: at least two points. Returns +inf when the path cannot be flown
// (zero end speed on a zero-length path gives 0).
double MinimumTimeAlongPath(const std::vector<Eigen::Vector3d>& path_m,
                            const PathTimeLimits& limits);

struct MissionTimeBound {
  bool ok = false;
  std::string message;  // Why not, when !ok.
  double time_s = 0.0;  // The bound.
  double path_length_m = 0.0;
};

// `true_map` as given to Fly (not inflated); limits from options.mpcc and the
// goal's tolerance and speed from `options`; it reads only the options of
// MissionTimeBoundOptions(options). The three stages below, in one call.
MissionTimeBound ComputeMissionTimeBound(const OccupancyGrid& true_map,
                                         const Eigen::Vector3d& start_m,
                                         const Eigen::Vector3d& goal_m,
                                         const FlightOptions& options);

// The map the bound plans on: the ESDF of `true_map` inflated by
// options.sensing.inflation_radius_m.
Esdf MissionEsdf(const OccupancyGrid& true_map, const FlightOptions& options);

// The bound's costly stage, the optimal A* over the whole map (most of its
// time: up to about 115 ms on the paper's 0.40 forests, against 7-12 ms for
// the rest). It depends only on the map, start, goal and
// MissionSearchOptions(options), so bounds whose other options differ (the
// reference's interpolation or guide points, the limits: the `original`
// profile against eva's) share it.
struct MissionSearch {
  AStarSummary astar;
  std::vector<Eigen::Vector3i> cells;
};
MissionSearch SearchMission(const Esdf& mission_esdf, const Eigen::Vector3d& start_m,
                            const Eigen::Vector3d& goal_m, const FlightOptions& options);

// The bound along `search`, made on `mission_esdf` (the same map, start and
// goal) with options of the same MissionSearchOptions.
MissionTimeBound BoundAlongSearch(const Esdf& mission_esdf, const MissionSearch& search,
                                  const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                                  const FlightOptions& options);

// The options the search depends on, the others at their defaults: the
// inflation and the reference's A* options (at heuristic weight 1).
FlightOptions MissionSearchOptions(const FlightOptions& options);

// The options the bound depends on, the others at their defaults: the
// inflation, the reference's options, the speed and acceleration limits, the
// goal's tolerance and speed. Two flights on the same map whose projections
// have no differing configuration key (DifferingFlightConfigKeys) have the
// same bound, so a sweep computes it once per map for its variants.
FlightOptions MissionTimeBoundOptions(const FlightOptions& options);

}  // namespace eva
