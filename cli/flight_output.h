// The files of a flight directory, as `eva fly` writes them:
//   flight.csv    what was flown (eva's CSV log: t, x, y, z, v, a, q)
//   plans.csv     every local plan's horizon, one row per knot, with its
//                 solve time and status (converged, iteration_limit,
//                 no_descent, failure)
//   reference.csv every reference, one row per knot
//   summary.json  FlightSummaryJson (eva/sim/flight_summary_json.h)
//   flight.bag    optional: the flight as nav_msgs/Odometry
//   flight.mcap   optional: the flight (nav_msgs/msg/Odometry, /eva/odometry)
//                 and every plan (nav_msgs/msg/Path, /eva/plan), ROS 2 MCAP
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "eva/sim/flight.h"

namespace eva::cli {

// The optional files of a flight directory.
struct FlightFiles {
  bool bag = false;
  bool mcap = false;
};

std::vector<std::string> FlightFileNames(const FlightFiles& files);
// Writes the files into `dir` (which must exist).
void WriteFlightDirectory(const std::string& dir, const FlightLog& log, const FlightFiles& files,
                          bool overwrite, const nlohmann::json& extra_summary);
// One line for stderr: outcome, time, length, speeds, clearance, solve time.
std::string FlightOneLine(const FlightSummary& summary);

}  // namespace eva::cli
