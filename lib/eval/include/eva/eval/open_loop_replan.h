// Open-loop replanning on a logged flight: what would the planner have
// planned at these instants, and how does it compare with what was flown?
//
// At every `every`-th logged sample (from the first, while at least one MPCC
// step of log is left), the logged state (position, velocity, acceleration)
// is the initial state; the reference is planned from there (A* to the log's
// last position, or along the logged path ahead of the sample with
// `along_route`: route_guide.h) and smoothed by the Low-level MPC, and the
// High-level MPCC is solved once from a cold start. The planned horizon is compared with the
// log over the same times (the log interpolated at the knots' times, within
// its span): position error (RMS and max), speed error (mean |planned speed
// - logged speed|), and the planned and flown mean speed and least clearance.
// The map is known in full (the true map, inflated as the planner's): on a
// map of more than planner.max_dense_voxels voxels, in the window a flight
// along the log would hold (map_window.h), moved with the log; A* then heads
// for where the line to the log's end leaves it, and the true field's
// clearances read at most sensing.esdf_update_radius_m. A window covering
// the map gives the whole-map results.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "eva/log/trajectory.h"
#include "eva/map/occupancy_grid.h"
#include "eva/map/sparse_occupancy.h"
#include "eva/path/route.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/sim/flight.h"

namespace eva {

struct OpenLoopOptions {
  int every = 20;  // Log samples between replans.
  // The references follow the logged path from each sample on (the route
  // the log took), instead of A* to its last position.
  bool along_route = false;
  FlightOptions planner;  // Its reference, mpcc and sensing.inflation_radius_m are used.
};

struct OpenLoopSample {
  double t_s = 0.0;  // Log time of the instant.
  int log_index = 0;
  bool ok = false;      // A reference was found.
  std::string message;  // Why not.
  int compared_knots = 0;
  double position_rms_m = 0.0, position_max_m = 0.0;
  double speed_error_mps = 0.0;
  double planned_mean_speed_mps = 0.0, logged_mean_speed_mps = 0.0;
  double planned_min_clearance_m = 0.0, logged_min_clearance_m = 0.0;
  double solve_ms = 0.0;
  std::vector<MpccKnotSample> horizon;  // t_s relative to the instant.
};

// `true_map`: obstacles, not inflated. Throws eva::Error when the log's first
// or last position lies outside the map (with the count of samples outside),
// or for invalid options.
std::vector<OpenLoopSample> ReplanOpenLoop(std::shared_ptr<const SparseOccupancy> true_map,
                                           const Trajectory& log, const OpenLoopOptions& options);
// The same on a dense map.
std::vector<OpenLoopSample> ReplanOpenLoop(const OccupancyGrid& true_map, const Trajectory& log,
                                           const OpenLoopOptions& options);

// The path the log took, as a route (its positions in order). Throws
// eva::Error when the log does not move (fewer than two distinct points).
Route LoggedRoute(const Trajectory& log);

// The number of samples of `log` outside the map's box.
int SamplesOutsideMap(const GridSpec& map, const Trajectory& log);

}  // namespace eva
