// The files of a flight directory, as `eva fly` writes them:
//   flight.csv    what was flown (eva's CSV log: t, x, y, z, v, a, q)
//   plans.csv     every local plan's horizon, one row per knot, with its
//                 solve time and status (converged, iteration_limit,
//                 no_descent, failure)
//   reference.csv every reference, one row per knot
//   summary.json  the run's description and FlightSummaryJson
//                 (eva/sim/flight_summary_json.h; FlightReport::SummaryJson)
//   flight.bag    optional: the flight as nav_msgs/Odometry
//   flight.mcap   optional: the flight (nav_msgs/msg/Odometry, /eva/odometry)
//                 and every plan (nav_msgs/msg/Path, /eva/plan), ROS 2 MCAP
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eva/sim/flight.h"

namespace eva {

// The optional files of a flight directory.
struct FlightFiles {
  bool bag = false;
  bool mcap = false;
};

std::vector<std::string> FlightFileNames(const FlightFiles& files);
// summary.json's object: `run` (what was flown, how) and the flight's
// summary (FlightSummaryJson).
nlohmann::json FlightSummaryFileJson(const nlohmann::json& run, const FlightSummary& summary);
// Writes the files into `dir` (which must exist); summary.json with `run`.
void WriteFlightDirectory(const std::string& dir, const FlightLog& log, const FlightFiles& files,
                          bool overwrite, const nlohmann::json& run);

}  // namespace eva
