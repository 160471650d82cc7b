// PlanReferenceOnMap: the use case of `eva plan reference` and Python's
// eva.plan_reference(): the first two layers of the planner (A* guide path,
// Low-level MPC reference; reference_planner.h) from a start to a goal, on
// the map's field (the planner's inflated map, known in full).
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "eva/app/map.h"
#include "eva/plan/reference_planner.h"

namespace eva {

struct ReferenceRequest {
  MapSource map;
  // Unset: the scenario's (the map being a scenario file).
  std::optional<Eigen::Vector3d> start_m, goal_m;
  ReferencePlannerOptions planner;
};

struct ReferenceReport {
  Map map;
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero(), goal_m = Eigen::Vector3d::Zero();
  ReferencePlannerOptions options;
  ReferencePlan plan;

  bool ok() const { return plan.ok(); }
  // summary.json: map, map_bounds, start, goal, astar {status, message,
  // expansions, time_ms, cells, path_length_m, clearance_m}; when a path was
  // found also guide, reference_clearance, reference, low_level_mpc and
  // total_ms.
  nlohmann::json Json() const;
  std::string GuideCsv() const;      // i,x,y,z
  std::string ReferenceCsv() const;  // theta,x,y,z,dx,dy,dz,distance per knot
  // Two or three lines for a terminal: A*, the Low-level MPC, the reference.
  std::string Text() const;
};

// Throws eva::Error for a start or goal missing without a scenario, not
// finite, outside the map or blocked (the message says which and why),
// invalid options or a map that does not load. A goal that no path reaches
// with the clearance is not an error: the report is not ok().
ReferenceReport PlanReferenceOnMap(const ReferenceRequest& request);

// `eva plan reference --out DIR` (created): summary.json and, when ok(),
// guide.csv, reference.csv and reference.png (the field at the start's
// height with the guide and the reference).
std::vector<std::string> ReferenceFileNames();
void WriteReferenceDirectory(const std::string& dir, const ReferenceReport& report, bool overwrite);

}  // namespace eva
