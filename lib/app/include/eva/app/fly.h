// Fly: the use case of `eva fly` and Python's eva.fly(): the planner flown in
// closed loop on a map (flight.h), with the description of the run that its
// summary.json carries.
//
// The mission is a route (its first point to its last), or a start and a
// goal; a start or goal not given is the scenario's when the map is a
// scenario file. The map is loaded (MapSource) with a grid that holds the
// route, or the start and the goal, with the margin around each; a Map
// given is taken as it is. The planner's inflation is
// request.options.sensing.inflation_radius_m: compose the options with the
// map's (flight_options.h).
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "eva/app/map.h"
#include "eva/app/route_file.h"
#include "eva/sim/flight.h"

namespace eva {

struct FlightRequest {
  MapSource map;
  std::optional<Eigen::Vector3d> start_m, goal_m;
  std::optional<RouteFile> route;  // Its path is empty for points not read from a file.
  // How messages name the start and the goal (the CLI: its options).
  std::string start_name = "the start", goal_name = "the goal";
  FlightOptions options;
  // Called once the map is loaded, before the flight (the CLI says what it flies).
  std::function<void(const Map&)> on_map_loaded;
};

struct FlightReport {
  FlightLog log;
  FlightMission mission;
  // What was flown, how: map, map_bounds, start, goal, route_file and
  // route_kind (along a route read from a file), planner, profile,
  // overridden, use_easa, sensing, unknown_is_occupied, vehicle, seed.
  nlohmann::json run;

  // summary.json: `run` and FlightSummaryJson (flight_summary_json.h).
  nlohmann::json SummaryJson() const;
  // One line: outcome, time, length, speeds, clearance, tracking, solve
  // time, replans, real-time factor.
  std::string OneLine() const;
  bool ReachedGoal() const { return log.summary.outcome == FlightOutcome::kGoal; }
};

// Throws eva::Error for a mission that is not given (no route, and a start
// or goal missing without a scenario), a route together with a start or
// goal, a start, goal or route point outside the map, invalid options, or a
// map that does not load.
FlightReport Fly(const FlightRequest& request);

// The flight itself on `map`: its sparse form flown through a window
// (flight.h) or its grid. Throws eva::Error as Fly (flight.h), and when a
// sparse map's blocks and the window's fields need more than
// memory_budget_bytes (with the figures and the options that change them).
FlightLog FlyOn(const Map& map, const FlightMission& mission, const FlightOptions& options,
                double memory_budget_bytes);

// The map's bounds and what set them: {"min": [...], "max": [...], "source": ...}.
nlohmann::json MapBoundsJson(const Map& map);
nlohmann::json Vec3Json(const Eigen::Vector3d& v);  // [x, y, z]

}  // namespace eva
