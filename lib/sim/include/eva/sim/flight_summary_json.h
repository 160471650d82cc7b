// FlightSummaryJson: a flight's summary as the JSON object of the
// summary.json that `eva fly` writes, and the dict eva.fly() returns in
// Python (one writer for both, so that they hold the same keys):
//   outcome, message, flight_time_s, path_length_m, mean_speed_mps,
//   max_speed_mps, min_clearance_m, max_acc_mps2, jerk_integral,
//   tracking_rms_m, tracking_max_m, mpcc_solve_ms {median, p99, max},
//   mpcc_solves, mpcc_failures, replans, collision_replans,
//   reference_failures, plan_resets, revealed_voxels, route_length_m,
//   route_progress_m and route_coverage_m (along a route only), sensing_ms,
//   reference_ms, sim_wall_s, realtime_factor (flight time / wall time; 0
//   without a wall time).
#pragma once

#include <nlohmann/json.hpp>

#include "eva/sim/flight.h"

namespace eva {

nlohmann::json FlightSummaryJson(const FlightSummary& summary);

}  // namespace eva
