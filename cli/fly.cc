// eva fly: the planner flown in closed loop on a map, offline.
//   eva fly (SCENARIO.yaml | --map MAP --start X Y Z --goal X Y Z) [--no-easa]
//       [--sensing full|range] [--vehicle ideal|quadrotor] [--seed S]
//       [--config P.yaml] [--bag] --out DIR
// Writes the flight directory (flight_output.h). Exit 0 when the goal was
// reached, 1 when the flight ended otherwise (collision, stuck, timeout,
// failure), 2 on bad input.
#include <iostream>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/map/map_loader.h"
#include "flight_arguments.h"
#include "flight_output.h"
#include "map_options.h"
#include "plots.h"

namespace eva::cli {
namespace {

struct FlyArguments {
  std::string scenario;
  MapArguments map;
  std::vector<double> start, goal;
  FlightArguments flight;
  bool bag = false;
  bool quiet = false;
  bool plot = false;
  std::string out;
  bool force = false;
};

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

int Run(const FlyArguments& args) {
  MapArguments map_args = args.map;
  Eigen::Vector3d start, goal;
  if (!args.scenario.empty()) {
    if (!map_args.path.empty()) throw Error("give a scenario or --map, not both");
    const Scenario scenario = ReadScenario(args.scenario);
    map_args.path = args.scenario;
    start = scenario.start_m;
    goal = scenario.goal_m;
  } else if (map_args.path.empty()) {
    throw Error("give a scenario SCENARIO.yaml or --map MAP --start X Y Z --goal X Y Z");
  } else if (args.start.empty() || args.goal.empty()) {
    throw Error("with --map, give --start X Y Z and --goal X Y Z");
  }
  if (!args.start.empty()) start = {args.start[0], args.start[1], args.start[2]};
  if (!args.goal.empty()) goal = {args.goal[0], args.goal[1], args.goal[2]};
  FlightOptions options = args.flight.ToOptions(map_args.inflation_radius_m);
  CheckOutputDirectory(args.out, FlightFileNames(args.bag), args.force);

  MapLoadOptions load = map_args.ToOptions();
  load.inflation_radius_m = 0.0;  // The true map; the planner inflates what it senses.
  const LoadedMap map = LoadMap(map_args.path, load);
  const GridSpec& spec = map.grid.spec();
  if (!spec.Contains(start)) throw Error("--start lies outside the map " + spec.DimsString());
  if (!spec.Contains(goal)) throw Error("--goal lies outside the map " + spec.DimsString());
  if (!args.quiet) {
    options.progress = [](const FlightProgress& p) {
      std::fprintf(stderr, "eva fly: t %5.1f s, %5.1f m to the goal, %.2f m/s, %d references\n",
                   p.t_s, p.distance_to_goal_m, p.speed_mps, p.references);
    };
  }
  std::cerr << "eva fly: " << map.summary.path << " (" << spec.DimsString() << " voxels), "
            << SensingModeName(options.sensing.mode) << " sensing"
            << (options.sensing.unknown_is_occupied ? " (unseen space occupied), " : ", ")
            << VehicleKindName(options.vehicle) << " vehicle, "
            << (options.planner == PlannerKind::kSddm
                    ? std::string("SDDM governor")
                    : std::string("MPCC, EASA ") + (options.mpcc.use_easa ? "on" : "off"))
            << "\n";
  const FlightLog log = Fly(map.grid, start, goal, options);

  nlohmann::json extra;
  extra["map"] = map.summary.path;
  extra["start"] = Vec(start);
  extra["goal"] = Vec(goal);
  extra["planner"] = PlannerKindName(options.planner);
  extra["use_easa"] = options.mpcc.use_easa;
  extra["sensing"] = SensingModeName(options.sensing.mode);
  extra["unknown_is_occupied"] = options.sensing.unknown_is_occupied;
  extra["vehicle"] = VehicleKindName(options.vehicle);
  extra["seed"] = options.quadrotor.seed;
  CreateOutputDirectory(args.out);
  WriteFlightDirectory(args.out, log, args.bag, args.force, extra);
  std::cerr << "eva fly: " << FlightOneLine(log.summary) << "\n";
  if (args.plot) RunPlotScript("plot_flight.py", {args.out, map.summary.path});
  if (log.summary.outcome != FlightOutcome::kGoal) {
    std::cerr << "eva fly: " << log.summary.message << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void AddFly(CLI::App* parent, int* exit_code) {
  auto args = std::make_shared<FlyArguments>();
  auto* cmd = parent->add_subcommand("fly", "Fly the planner in closed loop on a map (offline)");
  cmd->add_option("scenario", args->scenario, "Scenario YAML (map, start, goal)");
  args->map.Register(cmd, /*positional=*/false);
  cmd->add_option("--start", args->start, "Start X Y Z (m)")->expected(3);
  cmd->add_option("--goal", args->goal, "Goal X Y Z (m)")->expected(3);
  args->flight.Register(cmd);
  cmd->add_flag("--bag", args->bag, "Also write DIR/flight.bag (nav_msgs/Odometry)");
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->add_flag("--plot", args->plot, "Write DIR/plots/ (matplotlib)");
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_flag("--force", args->force, "Overwrite existing results");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

}  // namespace eva::cli
