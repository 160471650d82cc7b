// PlanLocal: the use case of `eva plan local` and Python's eva.plan_local():
// one High-level MPCC solve (high_level_mpcc.h) from a state on a reference,
// on the map's field (the planner's inflated map, known in full), with the
// verdict whether the plan is usable: every knot outside the inflated
// obstacles, its speed, acceleration and jerk within the limits up to
// kLimitTolerance (the limits are penalties, mpcc_residuals.h, which leave
// small excesses).
//
// Without a given progress theta the solve starts at the state's projection
// on the reference (its nearest point; on ties the first along it), without
// a given progress rate at the rate the state's velocity moves along the
// reference there (as the closed loop starts a reference).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eva/app/map.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/sim/flight.h"

namespace eva {

struct LocalPlanRequest {
  MapSource map;
  ReferenceTrajectory reference;
  std::string reference_name;  // For summary.json (the file it came from).
  MpccState state;             // Position, velocity, acceleration; theta below.
  std::optional<double> theta_s, theta_rate;
  FlightOptions options;  // Its mpcc and reference.interpolation are used.
};

struct LocalPlanReport {
  static constexpr double kLimitTolerance = 0.05;

  LocalPlanReport(Map map_in, const MpccState& initial_in)
      : map(std::move(map_in)), initial(initial_in) {}

  Map map;
  MpccState initial;  // With the progress and rate used.
  bool theta_given = false, theta_rate_given = false;
  FlightOptions options;
  std::string reference_name;
  LocalPlanSummary summary;
  std::vector<MpccKnotSample> horizon;
  double min_distance_m = 0.0, max_speed_mps = 0.0;
  double max_limit_ratio = 0.0;  // The largest of speed, acceleration, jerk over their limits.

  bool CollisionFree() const { return min_distance_m >= 0.0; }
  bool WithinLimits() const { return max_limit_ratio <= 1.0 + kLimitTolerance; }
  bool Usable() const { return CollisionFree() && WithinLimits(); }
  // summary.json: map, reference, profile, overridden, easa, horizon, dt_s,
  // iterations, evaluations, initial_cost, final_cost, costs {term: cost},
  // status, message, iteration_limit, solve_ms, theta {initial,
  // initial_source, initial_rate, initial_rate_source, final},
  // min_distance_m, max_speed_mps, usable {usable, collision_free,
  // within_limits, max_limit_ratio, limit_tolerance}.
  nlohmann::json Json() const;
  // horizon.csv: t,x,y,z,vx,vy,vz,ax,ay,az,jx,jy,jz,theta,theta_rate,eta,distance per knot.
  std::string HorizonCsv() const;
  // For a terminal: the solve, the progress, and why the plan is not usable.
  std::string Text() const;
};

// Throws eva::Error for a state that is not finite or lies outside the map,
// invalid MPCC options, or a map that does not load.
LocalPlanReport PlanLocal(const LocalPlanRequest& request);

// `eva plan local --out DIR` (created): horizon.csv and summary.json.
std::vector<std::string> LocalPlanFileNames();
void WriteLocalPlanDirectory(const std::string& dir, const LocalPlanReport& report, bool overwrite);

}  // namespace eva
