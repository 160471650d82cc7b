// eva replan: what the planner would have planned on a logged flight.
//   eva replan --map MAP --log LOG [--format F] [--topic T] [--every K]
//       [--no-closed-loop] [planner options as eva fly] --out DIR [--plot]
// Open loop (open_loop_replan.h): DIR/open_loop.csv, one row per instant.
// Closed loop: the planner re-flies from the log's start to its end
// (DIR/refly/, as eva fly writes it) and the flight is compared with the log
// (time from the start; the log interpolated at the flight's stamps).
// DIR/replan.json holds both summaries; a one-screen summary goes to stdout.
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/eval/open_loop_replan.h"
#include "eva/eval/statistics.h"
#include "eva/eval/trajectory_comparison.h"
#include "eva/eval/trajectory_metrics.h"
#include "eva/log/trajectory_io.h"
#include "eva/map/map_loader.h"
#include "flight_arguments.h"
#include "flight_output.h"
#include "map_options.h"
#include "plots.h"

namespace eva::cli {
namespace {

struct ReplanArguments {
  MapArguments map;
  std::string log, format = "auto", topic;
  bool skip_bad_rows = false;
  int every = 20;
  bool no_closed_loop = false;
  FlightArguments flight;
  std::string out;
  bool force = false, plot = false;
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

int Run(const ReplanArguments& args) {
  if (args.map.path.empty()) throw Error("give --map MAP");
  FlightOptions options = args.flight.ToOptions(args.map.inflation_radius_m);
  std::vector<std::string> files = {"replan.json", "open_loop.csv"};
  CheckOutputDirectory(args.out, files, args.force);
  TrajectoryReadOptions read;
  read.format = ParseTrajectoryFormat(args.format);
  read.topic = args.topic;
  read.skip_bad_rows = args.skip_bad_rows;
  TrajectoryReadSummary read_summary;
  const Trajectory log = ReadTrajectory(args.log, read, &read_summary);
  MapLoadOptions load = args.map.ToOptions();
  load.inflation_radius_m = 0.0;
  const LoadedMap map = LoadMap(args.map.path, load);

  OpenLoopOptions open;
  open.every = args.every;
  open.planner = options;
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
  nlohmann::json j;
  j["log"] = {{"path", args.log},
              {"format", read_summary.format},
              {"samples", log.size()},
              {"duration_s", log.duration_s()},
              {"velocity", log.velocity_source},
              {"samples_outside_map", SamplesOutsideMap(map.grid, log)}};
  if (!read_summary.topic.empty()) j["log"]["topic"] = read_summary.topic;
  j["map"] = map.summary.path;
  j["open_loop"] = {{"instants", samples.size()},
                    {"planned", ok},
                    {"every", args.every},
                    {"position_rms_m", {{"mean", rms_stats.mean}, {"max", rms_stats.max}}},
                    {"speed_error_mps", {{"mean", speed_stats.mean}, {"max", speed_stats.max}}},
                    {"solve_ms", {{"median", solve_stats.median}, {"max", solve_stats.max}}}};
  CreateOutputDirectory(args.out);
  const std::string dir = args.out + "/";
  WriteFileAtomically(dir + "open_loop.csv", args.force, OpenLoopCsv(samples));
  std::printf(
      "open loop: %d of %zu instants planned; planned vs logged over each horizon: "
      "position RMS mean %.3f m (max %.3f), speed error mean %.3f m/s\n",
      ok, samples.size(), rms_stats.mean, rms_stats.max, speed_stats.mean);
  int code = 0;
  if (!args.no_closed_loop) {
    const Eigen::Vector3d start = log.samples.front().position_m;
    const Eigen::Vector3d goal = log.samples.back().position_m;
    const FlightLog flight = Fly(map.grid, start, goal, options);
    CreateOutputDirectory(dir + "refly");
    WriteFlightDirectory(dir + "refly", flight, false, args.force,
                         {{"map", map.summary.path}, {"log", args.log}});
    const Esdf truth_esdf = Esdf::Compute(map.grid);
    const EsdfInterpolator truth(truth_esdf);
    const TrajectoryMetrics logged = ComputeTrajectoryMetrics(log, &truth);
    const FlightSummary& s = flight.summary;
    nlohmann::json c = {
        {"outcome", FlightOutcomeName(s.outcome)},
        {"flight_time_s", {{"replanned", s.flight_time_s}, {"logged", logged.duration_s}}},
        {"path_length_m", {{"replanned", s.path_length_m}, {"logged", logged.path_length_m}}},
        {"mean_speed_mps", {{"replanned", s.mean_speed_mps}, {"logged", logged.mean_speed_mps}}},
        {"max_speed_mps", {{"replanned", s.max_speed_mps}, {"logged", logged.max_speed_mps}}},
        {"min_clearance_m",
         {{"replanned", s.min_clearance_m}, {"logged", logged.min_clearance_m}}}};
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
    j["closed_loop"] = c;
    std::printf(
        "closed loop: %s; flight time %.2f s (logged %.2f), path %.1f m (logged %.1f), "
        "mean speed %.2f m/s (logged %.2f), min clearance %.2f m (logged %.2f)\n",
        FlightOutcomeName(s.outcome).c_str(), s.flight_time_s, logged.duration_s, s.path_length_m,
        logged.path_length_m, s.mean_speed_mps, logged.mean_speed_mps, s.min_clearance_m,
        logged.min_clearance_m);
    if (c["ape_m"].contains("rmse")) {
      std::printf(
          "             position difference from the log (same time from the start): "
          "RMSE %.3f m, max %.3f m\n",
          c["ape_m"]["rmse"].get<double>(), c["ape_m"]["max"].get<double>());
    }
    if (s.outcome != FlightOutcome::kGoal) code = 1;
  }
  WriteFileAtomically(dir + "replan.json", args.force, j.dump(2) + "\n");
  if (args.plot) RunPlotScript("plot_replan.py", {args.out, map.summary.path});
  return code;
}

}  // namespace

void AddReplan(CLI::App* parent, int* exit_code) {
  auto args = std::make_shared<ReplanArguments>();
  auto* cmd = parent->add_subcommand("replan", "Replan on a logged flight and compare");
  args->map.Register(cmd, /*positional=*/false);
  cmd->add_option("--log", args->log, "Logged flight (csv, tum, euroc, bag)")->required();
  cmd->add_option("--format", args->format, "Log format (auto, csv, tum, euroc, bag)")
      ->capture_default_str();
  cmd->add_option("--topic", args->topic, "Bag topic");
  cmd->add_flag("--skip-bad-rows", args->skip_bad_rows, "Skip and count malformed rows");
  cmd->add_option("--every", args->every, "Replan at every K-th logged sample")
      ->capture_default_str();
  cmd->add_flag("--no-closed-loop", args->no_closed_loop, "Only the open-loop replans");
  args->flight.Register(cmd);
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_flag("--force", args->force, "Overwrite existing results");
  cmd->add_flag("--plot", args->plot, "Write DIR/plots/ (matplotlib)");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

}  // namespace eva::cli
