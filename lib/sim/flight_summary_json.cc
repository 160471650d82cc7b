#include "eva/sim/flight_summary_json.h"

namespace eva {

nlohmann::json FlightSummaryJson(const FlightSummary& s) {
  nlohmann::json j;
  j["outcome"] = FlightOutcomeName(s.outcome);
  j["message"] = s.message;
  j["flight_time_s"] = s.flight_time_s;
  j["path_length_m"] = s.path_length_m;
  j["mean_speed_mps"] = s.mean_speed_mps;
  j["max_speed_mps"] = s.max_speed_mps;
  j["min_clearance_m"] = s.min_clearance_m;
  j["max_acc_mps2"] = s.max_acc_mps2;
  j["jerk_integral"] = s.jerk_integral;
  j["tracking_rms_m"] = s.tracking_rms_m;
  j["tracking_max_m"] = s.tracking_max_m;
  j["mpcc_solve_ms"] = {{"median", s.mpcc_solve_ms_median},
                        {"p99", s.mpcc_solve_ms_p99},
                        {"max", s.mpcc_solve_ms_max}};
  j["mpcc_solves"] = s.mpcc_solves;
  j["mpcc_failures"] = s.mpcc_failures;
  j["replans"] = s.replans;
  j["collision_replans"] = s.collision_replans;
  j["reference_failures"] = s.reference_failures;
  j["plan_resets"] = s.plan_resets;
  j["revealed_voxels"] = s.revealed_voxels;
  j["window_shifts"] = s.window_shifts;
  if (s.route_length_m > 0.0) {
    j["route_length_m"] = s.route_length_m;
    j["route_progress_m"] = s.route_progress_m;
    j["route_coverage_m"] = s.route_coverage_m;
  }
  j["sensing_ms"] = s.sensing_ms;
  j["reference_ms"] = s.reference_ms;
  j["sim_wall_s"] = s.sim_wall_s;
  j["realtime_factor"] = s.sim_wall_s > 0.0 ? s.flight_time_s / s.sim_wall_s : 0.0;
  return j;
}

}  // namespace eva
