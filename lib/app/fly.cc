#include "eva/app/fly.h"

#include <cstdio>

#include "eva/app/flight_directory.h"
#include "eva/app/flight_options.h"
#include "eva/common/error.h"
#include "eva/sim/flight_config.h"

namespace eva {
namespace {

FlightMission MissionOf(const FlightRequest& r) {
  if (r.route) {
    if (r.start_m || r.goal_m) {
      throw Error("a route sets the start and the goal (its first and last points); give either");
    }
    return FlightMission::AlongRoute(r.route->route);
  }
  std::optional<Eigen::Vector3d> start = r.start_m, goal = r.goal_m;
  if (!start || !goal) {
    const std::optional<Scenario> scenario = r.map.map ? std::nullopt : r.map.FindScenario();
    if (!scenario) throw Error("give a scenario file, or a map with start and goal, or a route");
    if (!start) start = scenario->start_m;
    if (!goal) goal = scenario->goal_m;
  }
  if (!start->allFinite()) throw Error("the start must be three finite numbers");
  if (!goal->allFinite()) throw Error("the goal must be three finite numbers");
  return FlightMission::ToGoal(*start, *goal);
}

void CheckInside(const FlightRequest& r, const FlightMission& mission, const GridSpec& spec) {
  if (mission.route) {
    if (const auto outside = FirstOutside(mission.route->points(), spec)) {
      const std::string file = r.route->path.empty() ? "the route" : r.route->path;
      throw Error(file + ": the route leaves the map's bounds: its point " + outside->sentence);
    }
  }
  const std::pair<const Eigen::Vector3d*, const std::string*> ends[] = {
      {&mission.start_m, &r.start_name}, {&mission.goal_m, &r.goal_name}};
  for (const auto& [point, name] : ends) {
    if (const auto outside = FirstOutside({*point}, spec)) {
      throw Error(*name + " lies outside the map: " + outside->point + " is not in " +
                  outside->bounds);
    }
  }
}

// A flight on a sparse map holds its blocks and the window's fields: both
// within the memory budget.
void CheckFlightMemory(const Map& map, const FlightMission& mission, const FlightOptions& options,
                       double budget_bytes) {
  if (!map.is_sparse()) return;
  const GridSpec window = FlightWindow(map.spec(), mission.start_m, options);
  const double blocks = map.true_sparse()->bytes();
  const double fields = static_cast<double>(window.NumVoxels()) * FlightBytesPerVoxel();
  if (blocks + fields <= budget_bytes) return;
  char msg[400];
  std::snprintf(msg, sizeof(msg),
                "%s: the flight needs %.3g GB (the map's %lld blocks %.3g GB, a window of %s "
                "voxels %.3g GB), over the memory budget of %.3g GB (raise it with "
                "--max-memory-gb, or narrow flight.window_m)",
                map.summary().path.c_str(), (blocks + fields) / 1e9,
                static_cast<long long>(map.true_sparse()->blocks()), blocks / 1e9,
                window.DimsString().c_str(), fields / 1e9, budget_bytes / 1e9);
  throw Error(msg);
}

}  // namespace

nlohmann::json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

nlohmann::json MapBoundsJson(const Map& map) {
  return {{"min", Vec3Json(map.spec().origin_m)},
          {"max", Vec3Json(map.spec().MaxCorner())},
          {"source", map.summary().bounds_source}};
}

FlightLog FlyOn(const Map& map, const FlightMission& mission, const FlightOptions& options,
                double memory_budget_bytes) {
  CheckFlightMemory(map, mission, options, memory_budget_bytes);
  return map.is_sparse() ? Fly(map.true_sparse(), mission, options)
                         : Fly(map.true_grid(), mission, options);
}

FlightReport Fly(const FlightRequest& request) {
  FlightReport report;
  report.mission = MissionOf(request);
  const FlightMission& mission = report.mission;
  CheckFlightOptions(request.options);
  const Map map = request.map.Resolve(
      mission.route ? mission.route->points()
                    : std::vector<Eigen::Vector3d>{mission.start_m, mission.goal_m});
  CheckInside(request, mission, map.spec());
  if (request.on_map_loaded) request.on_map_loaded(map);
  report.log = FlyOn(map, mission, request.options, request.map.options.memory_budget_bytes);

  const FlightOptions& o = request.options;
  nlohmann::json& run = report.run;
  run["map"] = map.summary().path;
  run["map_bounds"] = MapBoundsJson(map);
  run["start"] = Vec3Json(mission.start_m);
  run["goal"] = Vec3Json(mission.goal_m);
  if (request.route && !request.route->path.empty()) {
    run["route_file"] = request.route->path;
    run["route_kind"] = request.route->kind;
  }
  run["planner"] = o.planner;
  run["profile"] = o.profile;
  run["overridden"] = OverriddenProfileOptions(o);
  run["use_easa"] = o.mpcc.use_easa;
  run["sensing"] = SensingModeName(o.sensing.mode);
  run["unknown_is_occupied"] = o.sensing.unknown_is_occupied;
  run["vehicle"] = VehicleKindName(o.vehicle);
  run["seed"] = o.quadrotor.seed;
  return report;
}

nlohmann::json FlightReport::SummaryJson() const { return FlightSummaryFileJson(run, log.summary); }

std::string FlightReport::OneLine() const {
  const FlightSummary& s = log.summary;
  char line[512];
  std::snprintf(line, sizeof(line),
                "%s: %.2f s, %.1f m, mean %.2f m/s, max %.2f m/s, min clearance %.2f m, "
                "tracking RMS %.3f m, MPCC median %.2f ms (p99 %.2f), %d replans, %.0fx real "
                "time",
                FlightOutcomeName(s.outcome).c_str(), s.flight_time_s, s.path_length_m,
                s.mean_speed_mps, s.max_speed_mps, s.min_clearance_m, s.tracking_rms_m,
                s.mpcc_solve_ms_median, s.mpcc_solve_ms_p99, s.replans,
                s.sim_wall_s > 0 ? s.flight_time_s / s.sim_wall_s : 0.0);
  return line;
}

}  // namespace eva
