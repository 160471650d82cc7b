#include "eva/app/route_file.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "eva/app/points_csv.h"
#include "eva/common/error.h"
#include "eva/common/text_fields.h"

namespace eva {
namespace {

// A .csv of waypoints: a header with x, y and z and no time column, or a
// first row of exactly three numbers.
bool IsWaypointsCsv(const std::string& path) {
  if (LowerCase(std::filesystem::path(path).extension().string()) != ".csv") return false;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = SplitFields(line);
    if (f.empty()) continue;
    double probe;
    if (ParseFiniteNumber(f[0], &probe)) return f.size() == 3;
    const auto has = [&](const char* name) {
      return std::find(f.begin(), f.end(), name) != f.end();
    };
    return has("x") && has("y") && has("z") && !has("t") && !has("t_s") && !has("time");
  }
  return false;
}

}  // namespace

RouteFile ReadRouteFile(const std::string& path, const TrajectoryReadOptions& read) {
  if (!std::filesystem::is_regular_file(path)) throw Error(path + ": no such route file");
  std::vector<Eigen::Vector3d> points;
  std::string kind;
  if (read.format == "auto" && IsWaypointsCsv(path)) {
    points = ReadPointsCsv(path);
    kind = "waypoints";
  } else {
    TrajectoryReadOptions options = read;
    options.derive_missing = false;  // Positions only.
    TrajectoryReadSummary summary;
    for (const TrajectorySample& s : ReadTrajectory(path, options, &summary).samples) {
      points.push_back(s.position_m);
    }
    kind = summary.format;
  }
  try {
    return {path, Route(points), kind, static_cast<int64_t>(points.size())};
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

}  // namespace eva
