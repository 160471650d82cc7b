// Reading a route (`eva fly --route FILE`): any flight log eva reads (its
// positions in order), or a CSV of waypoints (columns x, y, z by name, or
// rows of exactly three numbers; no time column).
#pragma once

#include <string>

#include "eva/log/trajectory_io.h"
#include "eva/path/route.h"

namespace eva {

struct RouteFile {
  std::string path;  // The file read.
  Route route;
  std::string kind;    // "waypoints", or the log format read.
  int64_t points = 0;  // Waypoints or logged samples read.
};

// `read` applies to logs (format, topic, bad rows). Throws eva::Error naming
// the file, also for a route with fewer than two distinct points.
RouteFile ReadRouteFile(const std::string& path, const TrajectoryReadOptions& read);

}  // namespace eva
