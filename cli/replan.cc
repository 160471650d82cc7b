// eva replan: what the planner would have planned on a logged flight.
//   eva replan --map MAP --log LOG [--format F] [--topic T] [--route log|goal]
//       [--every K] [--no-closed-loop] [planner options as eva fly] [--margin M]
//       --out DIR [--plot [--plot-mode xy|xz|yz]]
// With --route log (default) every reference follows the path the log took,
// from the vehicle's progress along it (route_guide.h), and the re-flight
// flies the whole route; with --route goal each reference is an A* path to
// the log's last point.
// Open loop (open_loop_replan.h): DIR/open_loop.csv, one row per instant, and
// DIR/open_loop_plans.csv, every instant's horizon; DIR/log.csv is the log as
// read (eva's CSV), for the plots.
// Closed loop: the planner re-flies from the log's start to its end
// (DIR/refly/, as eva fly writes it) and the flight is compared with the log
// (time from the start; the log interpolated at the flight's stamps), with
// the re-flight's coverage of the route: the largest distance from a logged
// point to the re-flown path.
// DIR/replan.json holds both summaries; a one-screen summary goes to stdout.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/common/statistics.h"
#include "eva/eval/open_loop_replan.h"
#include "eva/eval/trajectory_comparison.h"
#include "eva/log/trajectory_io.h"
#include "eva/map/map_loader.h"
#include "eva/sim/flight_config.h"
#include "eva/sim/trajectory_metrics.h"
#include "flight_arguments.h"
#include "flight_output.h"
#include "log_reading.h"
#include "map_options.h"
#include "plots.h"

namespace eva::cli {
namespace {

struct ReplanArguments {
  MapArguments map;
  std::string log, format = "auto", topic, frame = "enu";
  std::string route = "log";
  bool skip_bad_rows = false, keep_invalid = false;
  int every = 20;
  bool no_closed_loop = false;
  FlightArguments flight;
  std::string out;
  bool force = false, plot = false;
  std::string plot_mode = "auto";
};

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

int Run(const ReplanArguments& args) {
  if (args.map.path.empty()) throw Error("give --map MAP");
  if (args.route != "log" && args.route != "goal") {
    throw Error("--route: '" + args.route + "' is neither log nor goal");
  }
  const bool along_route = args.route == "log";
  FlightOptions options = args.flight.ToOptions(args.map.inflation_radius_m);
  std::vector<std::string> files = {"replan.json", "open_loop.csv", "open_loop_plans.csv",
                                    "log.csv"};
  CheckOutputDirectory(args.out, files, args.force);
  TrajectoryReadOptions read;
  read.format = args.format;
  read.topic = args.topic;
  read.frame = args.frame;
  read.skip_bad_rows = args.skip_bad_rows;
  read.keep_invalid_estimates = args.keep_invalid;
  nlohmann::json j;
  const Trajectory log = ReadLogReporting(args.log, read, &j["log"]);
  std::optional<Route> route;
  if (along_route) {
    try {
      route.emplace(LoggedRoute(log));
    } catch (const Error& e) {
      throw Error(args.log + ": --route log needs a log that moves: " + e.what());
    }
  }
  MapLoadOptions load = args.map.ToOptions();
  load.inflation_radius_m = 0.0;
  for (const TrajectorySample& s : log.samples) load.contain_points.push_back(s.position_m);
  const LoadedMap map = LoadMap(args.map.path, load);
  if (along_route) {
    if (const auto outside = FirstOutside(load.contain_points, map.grid.spec())) {
      throw Error(args.log + ": the log leaves the map's bounds: sample " +
                  std::to_string(outside->index + 1) + " at " + outside->sentence);
    }
  }

  OpenLoopOptions open;
  open.every = args.every;
  open.planner = options;
  open.along_route = along_route;
  const std::vector<OpenLoopSample> samples = ReplanOpenLoop(map.grid, log, open);
  std::vector<double> rms, speed, solve;
  int ok = 0;
  for (const OpenLoopSample& s : samples) {
    if (!s.ok || s.compared_knots == 0) continue;
    ++ok;
    rms.push_back(s.position_rms_m);
    speed.push_back(s.speed_error_mps);
    solve.push_back(s.solve_ms);
  }
  const SampleStatistics rms_stats = ComputeStatistics(rms), speed_stats = ComputeStatistics(speed),
                         solve_stats = ComputeStatistics(solve);
  j["log"]["samples_outside_map"] = SamplesOutsideMap(map.grid, log);
  j["map"] = map.summary.path;
  j["map_bounds"] = MapBoundsJson(map);
  j["route"] = args.route;
  if (route) j["route_length_m"] = route->length_m();
  j["planner"] = {{"planner", options.planner},
                  {"profile", options.profile},
                  {"overridden", OverriddenProfileOptions(options)}};
  j["open_loop"] = {{"instants", samples.size()},
                    {"planned", ok},
                    {"every", args.every},
                    {"position_rms_m", {{"mean", rms_stats.mean}, {"max", rms_stats.max}}},
                    {"speed_error_mps", {{"mean", speed_stats.mean}, {"max", speed_stats.max}}},
                    {"solve_ms", {{"median", solve_stats.median}, {"max", solve_stats.max}}}};
  CreateOutputDirectory(args.out);
  const std::string dir = args.out + "/";
  WriteFileAtomically(dir + "open_loop.csv", args.force, OpenLoopCsv(samples));
  WriteFileAtomically(dir + "open_loop_plans.csv", args.force, OpenLoopPlansCsv(samples));
  WriteTrajectory(dir + "log.csv", log, "csv", args.force);
  std::printf(
      "open loop: %d of %zu instants planned (references %s); planned vs logged over each "
      "horizon: position RMS mean %.3f m (max %.3f), speed error mean %.3f m/s\n",
      ok, samples.size(), along_route ? "along the logged route" : "to the log's end",
      rms_stats.mean, rms_stats.max, speed_stats.mean);
  int code = 0;
  if (!args.no_closed_loop) {
    const FlightMission mission = route ? FlightMission::AlongRoute(*route)
                                        : FlightMission::ToGoal(log.samples.front().position_m,
                                                                log.samples.back().position_m);
    const FlightLog flight = Fly(map.grid, mission, options);
    CreateOutputDirectory(dir + "refly");
    WriteFlightDirectory(dir + "refly", flight, {}, args.force,
                         {{"map", map.summary.path},
                          {"log", args.log},
                          {"route", args.route},
                          {"planner", options.planner},
                          {"profile", options.profile}});
    const Esdf truth_esdf = Esdf::Compute(map.grid);
    const EsdfInterpolator truth(truth_esdf);
    const TrajectoryMetrics logged = ComputeTrajectoryMetrics(log, &truth);
    const FlightSummary& s = flight.summary;
    std::vector<Eigen::Vector3d> logged_points, flown_points;
    for (const TrajectorySample& p : log.samples) logged_points.push_back(p.position_m);
    for (const TrajectorySample& p : flight.flown.samples) flown_points.push_back(p.position_m);
    const double coverage = FarthestDistance(logged_points, flown_points);
    nlohmann::json c = {
        {"outcome", FlightOutcomeName(s.outcome)},
        {"flight_time_s", {{"replanned", s.flight_time_s}, {"logged", logged.duration_s}}},
        {"path_length_m", {{"replanned", s.path_length_m}, {"logged", logged.path_length_m}}},
        {"mean_speed_mps", {{"replanned", s.mean_speed_mps}, {"logged", logged.mean_speed_mps}}},
        {"max_speed_mps", {{"replanned", s.max_speed_mps}, {"logged", logged.max_speed_mps}}},
        {"min_clearance_m", {{"replanned", s.min_clearance_m}, {"logged", logged.min_clearance_m}}},
        {"route_coverage_m", coverage}};
    if (!s.message.empty()) c["message"] = s.message;
    if (flight.flown.samples.empty()) {
      // It failed before its first step (no reference to the route's first
      // point): nothing to compare.
      c["ape_m"] = {{"error", "the re-flight has no samples"}};
    } else {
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
    }
    j["closed_loop"] = c;
    std::printf(
        "closed loop: %s; flight time %.2f s (logged %.2f), path %.1f m (logged %.1f), "
        "mean speed %.2f m/s (logged %.2f), min clearance %.2f m (logged %.2f)\n",
        FlightOutcomeName(s.outcome).c_str(), s.flight_time_s, logged.duration_s, s.path_length_m,
        logged.path_length_m, s.mean_speed_mps, logged.mean_speed_mps, s.min_clearance_m,
        logged.min_clearance_m);
    if (flight.flown.samples.empty()) {
      std::printf("             route coverage: none (nothing was re-flown)\n");
    } else {
      std::printf(
          "             route coverage: every logged point within %.3f m of the re-flown path\n",
          coverage);
    }
    if (c["ape_m"].contains("rmse")) {
      std::printf(
          "             position difference from the log (same time from the start): "
          "RMSE %.3f m, max %.3f m\n",
          c["ape_m"]["rmse"].get<double>(), c["ape_m"]["max"].get<double>());
    }
    if (s.outcome != FlightOutcome::kGoal) {
      code = 1;
      if (!s.message.empty()) std::cerr << "eva replan: the re-flight: " << s.message << "\n";
    }
  }
  WriteFileAtomically(dir + "replan.json", args.force, j.dump(2) + "\n");
  if (args.plot) {
    RunPlotScript("plot_replan.py", {args.out, map.summary.path, "--plot-mode", args.plot_mode});
  }
  return code;
}

}  // namespace

void AddReplan(CLI::App* parent, int* exit_code) {
  auto args = std::make_shared<ReplanArguments>();
  auto* cmd = parent->add_subcommand("replan", "Replan on a logged flight and compare");
  args->map.Register(cmd, /*positional=*/false);
  args->map.RegisterMargin(cmd);
  cmd->add_option("--log", args->log, "Logged flight (see eva log formats)")->required();
  cmd->add_option("--format", args->format, "Log format (auto, " + FormatNames() + ")")
      ->capture_default_str();
  cmd->add_option("--topic", args->topic, kTopicHelp);
  cmd->add_option("--frame", args->frame, kFrameHelp)->capture_default_str();
  cmd->add_option("--route", args->route,
                  "References along the logged path (log) or by A* to its last point (goal)")
      ->capture_default_str();
  cmd->add_flag("--skip-bad-rows", args->skip_bad_rows, "Skip and count malformed rows");
  cmd->add_flag("--keep-invalid", args->keep_invalid, kKeepInvalidHelp);
  cmd->add_option("--every", args->every, "Replan at every K-th logged sample")
      ->capture_default_str();
  cmd->add_flag("--no-closed-loop", args->no_closed_loop, "Only the open-loop replans");
  args->flight.Register(cmd);
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_flag("--force", args->force, "Overwrite existing results");
  cmd->add_flag("--plot", args->plot, "Write DIR/plots/ (matplotlib)");
  AddPlotModeOption(cmd, &args->plot_mode);
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

}  // namespace eva::cli
