// ReplanLog: the use case of `eva replan` and Python's eva.replan(): what the
// planner would have planned on a logged flight, and how it compares with
// what was flown.
//
// Open loop (open_loop_replan.h): at every `every`-th logged sample the
// planner plans from the logged state, once, and the plan is compared with
// the log over its horizon. Closed loop: the planner re-flies the log from
// its start to its end (along its route, or to its last point) and the
// flight is compared with the log: flight time, path length, speeds,
// clearance (on the true map), the position difference at the same time
// from the start (the log interpolated at the flight's stamps), and the
// re-flight's coverage of the route (the largest distance from a logged
// point to the re-flown path). The map is loaded (MapSource) with a grid
// that holds every logged sample with the margin around it.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eva/app/log_reading.h"
#include "eva/app/map.h"
#include "eva/eval/open_loop_replan.h"
#include "eva/sim/flight.h"

namespace eva {

struct ReplanRequest {
  MapSource map;
  // The log: read already (`log`: ReadLog, or a trajectory given with its
  // summary's format "array"), or else the file `log_path` read with `read`.
  std::string log_path;  // Names the log in messages and refly/summary.json.
  TrajectoryReadOptions read;
  std::optional<LogRead> log;
  // References along the path the log took (route "log"), or by A* to its
  // last point (route "goal").
  bool along_route = true;
  int every = 20;  // Logged samples between open-loop instants.
  bool closed_loop = true;
  FlightOptions options;  // Compose them with the map's inflation (flight_options.h).
};

struct ReplanReport {
  LogRead log;  // As read.
  std::vector<OpenLoopSample> open_loop;
  std::optional<FlightLog> refly;  // With closed_loop.
  // replan.json: log, map, map_bounds, route, route_length_m, planner,
  // open_loop {instants, planned, every, position_rms_m, speed_error_mps,
  // solve_ms}, closed_loop {outcome, flight_time_s, path_length_m,
  // mean_speed_mps, max_speed_mps, min_clearance_m (replanned, logged),
  // route_coverage_m, ape_m, message}.
  nlohmann::json json;
  // The description that refly/summary.json carries: map, log, route, planner, profile.
  nlohmann::json refly_run;

  // The summary for a terminal: a line for the open loop and, with the
  // closed loop, three or four for it.
  std::string Text() const;
  // Whether the re-flight (if any) reached the log's end; why not.
  bool ReflightReachedGoal() const;
};

// Throws eva::Error for a log that does not read, a log that does not move
// (along its route), a log outside the map's bounds, invalid options, or a
// map that does not load.
ReplanReport ReplanLog(const ReplanRequest& request);

// The files `eva replan --out DIR` writes into `dir` (created):
// replan.json, open_loop.csv (one row per instant), open_loop_plans.csv
// (every instant's horizon), log.csv (the log as read, eva's CSV) and, with
// the closed loop, refly/ (as `eva fly` writes a flight).
std::vector<std::string> ReplanFileNames();
void WriteReplanDirectory(const std::string& dir, const ReplanReport& report, bool overwrite);

}  // namespace eva
