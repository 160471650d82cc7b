#include "eva/app/replan.h"

#include <cstdio>

#include "eva/app/flight_directory.h"
#include "eva/app/flight_options.h"
#include "eva/app/fly.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/common/statistics.h"
#include "eva/eval/trajectory_comparison.h"
#include "eva/sim/flight_config.h"
#include "eva/sim/map_window.h"
#include "eva/sim/trajectory_metrics.h"

namespace eva {
namespace {

std::string OpenLoopCsv(const std::vector<OpenLoopSample>& samples) {
  std::string out =
      "t,log_index,ok,knots,position_rms_m,position_max_m,speed_error_mps,planned_speed_mps,"
      "logged_speed_mps,planned_min_clearance_m,logged_min_clearance_m,solve_ms\n";
  char row[256];
  for (const OpenLoopSample& s : samples) {
    std::snprintf(row, sizeof(row), "%.6f,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                  s.t_s, s.log_index, s.ok ? 1 : 0, s.compared_knots, s.position_rms_m,
                  s.position_max_m, s.speed_error_mps, s.planned_mean_speed_mps,
                  s.logged_mean_speed_mps, s.planned_min_clearance_m, s.logged_min_clearance_m,
                  s.solve_ms);
    out += row;
  }
  return out;
}

// Every instant's planned horizon: instant (row of open_loop.csv), log time
// of the knot, position.
std::string OpenLoopPlansCsv(const std::vector<OpenLoopSample>& samples) {
  std::string out = "instant,t,x,y,z\n";
  char row[160];
  for (size_t i = 0; i < samples.size(); ++i) {
    for (const MpccKnotSample& k : samples[i].horizon) {
      std::snprintf(row, sizeof(row), "%zu,%.4f,%.5f,%.5f,%.5f\n", i, samples[i].t_s + k.t_s,
                    k.position_m.x(), k.position_m.y(), k.position_m.z());
      out += row;
    }
  }
  return out;
}

nlohmann::json OpenLoopJson(const std::vector<OpenLoopSample>& samples, int every) {
  std::vector<double> rms, speed, solve;
  for (const OpenLoopSample& s : samples) {
    if (!s.ok || s.compared_knots == 0) continue;
    rms.push_back(s.position_rms_m);
    speed.push_back(s.speed_error_mps);
    solve.push_back(s.solve_ms);
  }
  const SampleStatistics r = ComputeStatistics(rms), v = ComputeStatistics(speed),
                         t = ComputeStatistics(solve);
  return {{"instants", samples.size()},
          {"planned", rms.size()},
          {"every", every},
          {"position_rms_m", {{"mean", r.mean}, {"max", r.max}}},
          {"speed_error_mps", {{"mean", v.mean}, {"max", v.max}}},
          {"solve_ms", {{"median", t.median}, {"max", t.max}}}};
}

// The re-flight against the log: replanned and logged figures, the route's
// coverage, the position difference at the same time from the start.
nlohmann::json ClosedLoopJson(const Map& map, const Trajectory& log, const FlightLog& flight,
                              const FlightOptions& options) {
  const TrajectoryMetrics logged = ComputeTrajectoryMetrics(log, map.true_sparse(), options);
  const FlightSummary& s = flight.summary;
  std::vector<Eigen::Vector3d> logged_points, flown_points;
  for (const TrajectorySample& p : log.samples) logged_points.push_back(p.position_m);
  for (const TrajectorySample& p : flight.flown.samples) flown_points.push_back(p.position_m);
  nlohmann::json c = {
      {"outcome", FlightOutcomeName(s.outcome)},
      {"flight_time_s", {{"replanned", s.flight_time_s}, {"logged", logged.duration_s}}},
      {"path_length_m", {{"replanned", s.path_length_m}, {"logged", logged.path_length_m}}},
      {"mean_speed_mps", {{"replanned", s.mean_speed_mps}, {"logged", logged.mean_speed_mps}}},
      {"max_speed_mps", {{"replanned", s.max_speed_mps}, {"logged", logged.max_speed_mps}}},
      {"min_clearance_m", {{"replanned", s.min_clearance_m}, {"logged", logged.min_clearance_m}}},
      {"route_coverage_m", FarthestDistance(logged_points, flown_points)}};
  if (!s.message.empty()) c["message"] = s.message;
  if (flight.flown.samples.empty()) {
    // It failed before its first step (no reference to the route's first
    // point): nothing to compare.
    c["ape_m"] = {{"error", "the re-flight has no samples"}};
    return c;
  }
  CompareOptions compare;
  compare.association.interpolate = true;
  compare.association.max_gap_s = 1.0;
  compare.association.est_time_offset_s =
      log.samples.front().t_s - flight.flown.samples.front().t_s + options.control_period_s;
  try {
    const TrajectoryComparison cmp = CompareTrajectories(log, flight.flown, compare);
    c["ape_m"] = {{"rmse", cmp.position.rmse},
                  {"mean", cmp.position.mean},
                  {"max", cmp.position.max},
                  {"pairs", cmp.association.matched()}};
  } catch (const Error& e) {
    c["ape_m"] = {{"error", e.what()}};
  }
  return c;
}

}  // namespace

ReplanReport ReplanLog(const ReplanRequest& request) {
  ReplanReport report;
  const std::string& name = request.log_path.empty() ? std::string("the log") : request.log_path;
  CheckFlightOptions(request.options);
  report.log = request.log ? *request.log : ReadLog(request.log_path, request.read);
  const Trajectory& log = report.log.trajectory;
  nlohmann::json& j = report.json;
  j["log"] = report.log.Json();
  std::optional<Route> route;
  if (request.along_route) {
    try {
      route.emplace(LoggedRoute(log));
    } catch (const Error& e) {
      throw Error(name + ": --route log needs a log that moves: " + e.what());
    }
  }
  std::vector<Eigen::Vector3d> samples;
  for (const TrajectorySample& s : log.samples) samples.push_back(s.position_m);
  const Map map = request.map.Resolve(samples);
  if (request.along_route) {
    if (const auto outside = FirstOutside(samples, map.spec())) {
      throw Error(name + ": the log leaves the map's bounds: sample " +
                  std::to_string(outside->index + 1) + " at " + outside->sentence);
    }
  }
  OpenLoopOptions open;
  open.every = request.every;
  open.planner = request.options;
  open.along_route = request.along_route;
  report.open_loop = ReplanOpenLoop(map.true_sparse(), log, open);

  const FlightOptions& options = request.options;
  const std::string route_name = request.along_route ? "log" : "goal";
  j["log"]["samples_outside_map"] = SamplesOutsideMap(map.spec(), log);
  j["map"] = map.summary().path;
  j["map_bounds"] = MapBoundsJson(map);
  j["route"] = route_name;
  if (route) j["route_length_m"] = route->length_m();
  j["planner"] = {{"planner", options.planner},
                  {"profile", options.profile},
                  {"overridden", OverriddenProfileOptions(options)}};
  j["open_loop"] = OpenLoopJson(report.open_loop, request.every);
  if (request.closed_loop) {
    const FlightMission mission = route ? FlightMission::AlongRoute(*route)
                                        : FlightMission::ToGoal(log.samples.front().position_m,
                                                                log.samples.back().position_m);
    report.refly = FlyOn(map, mission, options, request.map.options.memory_budget_bytes);
    report.refly_run = {{"map", map.summary().path},
                        {"log", request.log_path},
                        {"route", route_name},
                        {"planner", options.planner},
                        {"profile", options.profile}};
    j["closed_loop"] = ClosedLoopJson(map, log, *report.refly, options);
  }
  return report;
}

bool ReplanReport::ReflightReachedGoal() const {
  return !refly || refly->summary.outcome == FlightOutcome::kGoal;
}

std::string ReplanReport::Text() const {
  const nlohmann::json& o = json["open_loop"];
  char line[512];
  std::snprintf(
      line, sizeof(line),
      "open loop: %d of %zu instants planned (references %s); planned vs logged over each "
      "horizon: position RMS mean %.3f m (max %.3f), speed error mean %.3f m/s\n",
      o["planned"].get<int>(), open_loop.size(),
      json["route"] == "log" ? "along the logged route" : "to the log's end",
      o["position_rms_m"]["mean"].get<double>(), o["position_rms_m"]["max"].get<double>(),
      o["speed_error_mps"]["mean"].get<double>());
  std::string text = line;
  if (!refly) return text;
  const nlohmann::json& c = json["closed_loop"];
  const auto pair = [&](const char* key, const char* which) { return c[key][which].get<double>(); };
  std::snprintf(line, sizeof(line),
                "closed loop: %s; flight time %.2f s (logged %.2f), path %.1f m (logged %.1f), "
                "mean speed %.2f m/s (logged %.2f), min clearance %.2f m (logged %.2f)\n",
                c["outcome"].get<std::string>().c_str(), pair("flight_time_s", "replanned"),
                pair("flight_time_s", "logged"), pair("path_length_m", "replanned"),
                pair("path_length_m", "logged"), pair("mean_speed_mps", "replanned"),
                pair("mean_speed_mps", "logged"), pair("min_clearance_m", "replanned"),
                pair("min_clearance_m", "logged"));
  text += line;
  if (refly->flown.samples.empty()) {
    text += "             route coverage: none (nothing was re-flown)\n";
  } else {
    std::snprintf(
        line, sizeof(line),
        "             route coverage: every logged point within %.3f m of the re-flown path\n",
        c["route_coverage_m"].get<double>());
    text += line;
  }
  if (c["ape_m"].contains("rmse")) {
    std::snprintf(line, sizeof(line),
                  "             position difference from the log (same time from the start): "
                  "RMSE %.3f m, max %.3f m\n",
                  c["ape_m"]["rmse"].get<double>(), c["ape_m"]["max"].get<double>());
    text += line;
  }
  return text;
}

std::vector<std::string> ReplanFileNames() {
  return {"replan.json", "open_loop.csv", "open_loop_plans.csv", "log.csv"};
}

void WriteReplanDirectory(const std::string& dir, const ReplanReport& report, bool overwrite) {
  CreateOutputDirectory(dir);
  const std::string d = dir + "/";
  WriteFileAtomically(d + "open_loop.csv", overwrite, OpenLoopCsv(report.open_loop));
  WriteFileAtomically(d + "open_loop_plans.csv", overwrite, OpenLoopPlansCsv(report.open_loop));
  WriteTrajectory(d + "log.csv", report.log.trajectory, "csv", overwrite);
  if (report.refly) {
    CreateOutputDirectory(d + "refly");
    WriteFlightDirectory(d + "refly", *report.refly, {}, overwrite, report.refly_run);
  }
  WriteFileAtomically(d + "replan.json", overwrite, report.json.dump(2) + "\n");
}

}  // namespace eva
