// eva fly: the planner flown in closed loop on a map, offline.
//   eva fly (SCENARIO.yaml | --map MAP (--start X Y Z --goal X Y Z | --route FILE))
//       [--no-easa] [--sensing full|range] [--vehicle ideal|quadrotor] [--seed S]
//       [--config P.yaml] [--margin M] [--bag] [--mcap] --out DIR
// With --route, the references follow the route (a log or waypoints,
// route_file.h) from its first point to its last.
// Writes the flight directory (flight_output.h). Exit 0 when the goal was
// reached, 1 when the flight ended otherwise (collision, stuck, timeout,
// failure), 2 on bad input.
#include <iostream>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/map/map_loader.h"
#include "eva/sim/flight_config.h"
#include "flight_arguments.h"
#include "flight_output.h"
#include "log_reading.h"
#include "map_options.h"
#include "plots.h"
#include "route_file.h"

namespace eva::cli {
namespace {

struct FlyArguments {
  std::string scenario;
  MapArguments map;
  std::vector<double> start, goal;
  std::string route, route_format = "auto", route_topic;
  FlightArguments flight;
  FlightFiles files;
  bool quiet = false;
  bool plot = false;
  std::string plot_mode = "auto";
  std::string out;
  bool force = false;
};

int Run(const FlyArguments& args) {
  MapArguments map_args = args.map;
  FlightMission mission;
  std::string route_kind;
  if (!args.scenario.empty()) {
    if (!map_args.path.empty()) throw Error("give a scenario or --map, not both");
    const Scenario scenario = ReadScenario(args.scenario);
    map_args.path = args.scenario;
    mission = FlightMission::ToGoal(scenario.start_m, scenario.goal_m);
  } else if (map_args.path.empty()) {
    throw Error(
        "give a scenario SCENARIO.yaml or --map MAP with --start X Y Z --goal X Y Z or --route "
        "FILE");
  } else if (args.route.empty() && (args.start.empty() || args.goal.empty())) {
    throw Error("with --map, give --start X Y Z and --goal X Y Z, or --route FILE");
  }
  if (!args.route.empty()) {
    if (!args.start.empty() || !args.goal.empty()) {
      throw Error(
          "--route sets the start and the goal (its first and last points); drop "
          "--start and --goal");
    }
    TrajectoryReadOptions read;
    read.format = args.route_format;
    read.topic = args.route_topic;
    const RouteFile route = ReadRouteFile(args.route, read);
    route_kind = route.kind;
    mission = FlightMission::AlongRoute(route.route);
  }
  if (!args.start.empty()) mission.start_m = {args.start[0], args.start[1], args.start[2]};
  if (!args.goal.empty()) mission.goal_m = {args.goal[0], args.goal[1], args.goal[2]};
  if (!mission.start_m.allFinite()) throw Error("--start must be three finite numbers");
  if (!mission.goal_m.allFinite()) throw Error("--goal must be three finite numbers");
  FlightOptions options = args.flight.ToOptions(map_args.inflation_radius_m);
  CheckOutputDirectory(args.out, FlightFileNames(args.files), args.force);

  MapLoadOptions load = map_args.ToOptions();
  load.inflation_radius_m = 0.0;  // The true map; the planner inflates what it senses.
  load.contain_points = mission.route
                            ? mission.route->points()
                            : std::vector<Eigen::Vector3d>{mission.start_m, mission.goal_m};
  const LoadedMap map = LoadMap(map_args.path, load);
  const GridSpec& spec = map.grid.spec();
  if (mission.route) {
    if (const auto outside = FirstOutside(mission.route->points(), spec)) {
      throw Error(args.route + ": the route leaves the map's bounds: its point " +
                  outside->sentence);
    }
  }
  if (!spec.Contains(mission.start_m))
    throw Error("--start lies outside the map " + spec.DimsString());
  if (!spec.Contains(mission.goal_m))
    throw Error("--goal lies outside the map " + spec.DimsString());
  if (!args.quiet) {
    options.progress = [](const FlightProgress& p) {
      std::fprintf(stderr, "eva fly: t %5.1f s, %5.1f m to the goal, %.2f m/s, %d references\n",
                   p.t_s, p.distance_to_goal_m, p.speed_mps, p.references);
    };
  }
  std::cerr << "eva fly: " << map.summary.path << " (" << spec.DimsString() << " voxels), "
            << SensingModeName(options.sensing.mode) << " sensing"
            << (options.sensing.unknown_is_occupied ? " (unseen space occupied), " : ", ")
            << VehicleKindName(options.vehicle) << " vehicle, planner " << options.planner
            << " (profile " << options.profile << ", EASA "
            << (options.mpcc.use_easa ? "on" : "off") << ")\n";
  const FlightLog log = Fly(map.grid, mission, options);

  nlohmann::json extra;
  extra["map"] = map.summary.path;
  extra["map_bounds"] = MapBoundsJson(map);
  extra["start"] = Vec3Json(mission.start_m);
  extra["goal"] = Vec3Json(mission.goal_m);
  if (mission.route) {
    extra["route_file"] = args.route;
    extra["route_kind"] = route_kind;
  }
  extra["planner"] = options.planner;
  extra["profile"] = options.profile;
  extra["overridden"] = OverriddenProfileOptions(options);
  extra["use_easa"] = options.mpcc.use_easa;
  extra["sensing"] = SensingModeName(options.sensing.mode);
  extra["unknown_is_occupied"] = options.sensing.unknown_is_occupied;
  extra["vehicle"] = VehicleKindName(options.vehicle);
  extra["seed"] = options.quadrotor.seed;
  CreateOutputDirectory(args.out);
  WriteFlightDirectory(args.out, log, args.files, args.force, extra);
  std::cerr << "eva fly: " << FlightOneLine(log.summary) << "\n";
  if (args.plot) {
    RunPlotScript("plot_flight.py", {args.out, map.summary.path, "--plot-mode", args.plot_mode});
  }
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
  cmd->add_option("--route", args->route,
                  "Fly along a route: a flight log (any format eva reads) or a CSV of waypoints "
                  "x,y,z; its first point is the start, its last the goal");
  cmd->add_option("--route-format", args->route_format,
                  "Format of a --route log (default: from the file; " + FormatNames() + ")");
  cmd->add_option("--route-topic", args->route_topic, "Topic of a --route bag");
  args->map.RegisterMargin(cmd);
  args->flight.Register(cmd);
  cmd->add_flag("--bag", args->files.bag, "Also write DIR/flight.bag (nav_msgs/Odometry)");
  cmd->add_flag("--mcap", args->files.mcap,
                "Also write DIR/flight.mcap (ROS 2: /eva/odometry and every plan on /eva/plan)");
  cmd->add_flag("--quiet", args->quiet, "No progress lines");
  cmd->add_flag("--plot", args->plot, "Write DIR/plots/ (matplotlib)");
  AddPlotModeOption(cmd, &args->plot_mode);
  cmd->add_option("--out", args->out, "Output directory")->required();
  cmd->add_flag("--force", args->force, "Overwrite existing results");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

}  // namespace eva::cli
