// eva fly: the planner flown in closed loop on a map, offline.
//   eva fly (SCENARIO.yaml | --map MAP (--start X Y Z --goal X Y Z | --route FILE))
//       [--no-easa] [--sensing full|range] [--vehicle ideal|quadrotor] [--seed S]
//       [--config P.yaml] [--margin M] [--bag] [--mcap] --out DIR
// With --route, the references follow the route (a log or waypoints,
// route_file.h) from its first point to its last.
// Writes the flight directory (flight_directory.h). Exit 0 when the goal was
// reached, 1 when the flight ended otherwise (collision, stuck, timeout,
// failure), 2 on bad input.
#include "eva/app/fly.h"

#include <iostream>

#include "commands.h"
#include "eva/app/flight_directory.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "flight_arguments.h"
#include "log_reading.h"
#include "map_options.h"
#include "plots.h"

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

// The request, with the CLI's own checks of which arguments go together.
FlightRequest Request(const FlyArguments& args) {
  FlightRequest r;
  MapArguments map = args.map;
  if (!args.scenario.empty()) {
    if (!map.path.empty()) throw Error("give a scenario or --map, not both");
    map.path = args.scenario;
  } else if (map.path.empty()) {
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
    r.route = ReadRouteFile(args.route, read);
  }
  if (!args.start.empty()) r.start_m = Eigen::Vector3d(args.start[0], args.start[1], args.start[2]);
  if (!args.goal.empty()) r.goal_m = Eigen::Vector3d(args.goal[0], args.goal[1], args.goal[2]);
  if (r.start_m && !r.start_m->allFinite()) throw Error("--start must be three finite numbers");
  if (r.goal_m && !r.goal_m->allFinite()) throw Error("--goal must be three finite numbers");
  r.start_name = "--start";
  r.goal_name = "--goal";
  r.map = map.Source();
  r.options = args.flight.ToOptions(map.inflation_radius_m);
  if (!args.quiet) {
    r.options.progress = [](const FlightProgress& p) {
      std::fprintf(stderr, "eva fly: t %5.1f s, %5.1f m to the goal, %.2f m/s, %d references\n",
                   p.t_s, p.distance_to_goal_m, p.speed_mps, p.references);
    };
  }
  return r;
}

int Run(const FlyArguments& args) {
  FlightRequest request = Request(args);
  CheckOutputDirectory(args.out, FlightFileNames(args.files), args.force);
  const FlightOptions& o = request.options;
  request.on_map_loaded = [&o](const Map& map) {
    std::cerr << "eva fly: " << map.summary().path << " (" << map.spec().DimsString()
              << " voxels), " << SensingModeName(o.sensing.mode) << " sensing"
              << (o.sensing.unknown_is_occupied ? " (unseen space occupied), " : ", ")
              << VehicleKindName(o.vehicle) << " vehicle, planner " << o.planner << " (profile "
              << o.profile << ", EASA " << (o.mpcc.use_easa ? "on" : "off") << ")\n";
  };
  const FlightReport report = Fly(request);
  CreateOutputDirectory(args.out);
  WriteFlightDirectory(args.out, report.log, args.files, args.force, report.run);
  std::cerr << "eva fly: " << report.OneLine() << "\n";
  if (args.plot) {
    RunPlotScript("plot_flight.py",
                  {args.out, report.run["map"].get<std::string>(), "--plot-mode", args.plot_mode});
  }
  if (!report.ReachedGoal()) {
    std::cerr << "eva fly: " << report.log.summary.message << "\n";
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
