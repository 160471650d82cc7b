// eva plan reference: A* guide path and Low-level MPC reference on a map.
//   eva plan reference --map MAP (--scenario S.yaml | --start X Y Z --goal X Y Z) --out DIR
// The use case is PlanReferenceOnMap (eva/app/plan_reference.h). Writes
// DIR/guide.csv, DIR/reference.csv, DIR/summary.json and a picture,
// DIR/reference.png. Exit 2 when the start or goal is outside the map or
// blocked, 1 when no path exists.
#include "eva/app/plan_reference.h"

#include <iostream>
#include <memory>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "log_reading.h"
#include "map_options.h"

namespace eva::cli {
namespace {

struct ReferenceArguments {
  MapArguments map;
  std::string scenario;
  std::vector<double> start, goal;
  std::vector<double> height_band;
  ReferencePlannerOptions planner;
  std::string interpolation = "tricubic";
  std::string out;
  bool force = false;
};

int Run(ReferenceArguments args) {
  ReferenceRequest request;
  MapArguments map_args = args.map;
  if (!args.scenario.empty()) {
    const Scenario scenario = ReadScenario(args.scenario);
    if (map_args.path.empty()) map_args.path = args.scenario;
    request.start_m = scenario.start_m;
    request.goal_m = scenario.goal_m;
  } else if (map_args.path.empty()) {
    throw Error("give --map MAP or --scenario S.yaml");
  }
  if (!args.start.empty())
    request.start_m = Eigen::Vector3d(args.start[0], args.start[1], args.start[2]);
  if (!args.goal.empty())
    request.goal_m = Eigen::Vector3d(args.goal[0], args.goal[1], args.goal[2]);
  if (args.scenario.empty() && (args.start.empty() || args.goal.empty())) {
    throw Error("give --start X Y Z and --goal X Y Z, or --scenario S.yaml");
  }
  if (!request.start_m->allFinite()) throw Error("--start must be three finite numbers");
  if (!request.goal_m->allFinite()) throw Error("--goal must be three finite numbers");
  if (args.height_band.size() == 2) {
    args.planner.astar.min_z_m = args.height_band[0];
    args.planner.astar.max_z_m = args.height_band[1];
  }
  args.planner.interpolation = ParseInterpolation(args.interpolation);
  std::string error;
  if (!args.planner.IsValid(&error)) throw Error(error);
  request.planner = args.planner;
  request.map = map_args.Source();
  CheckOutputDirectory(args.out, ReferenceFileNames(), args.force);
  const ReferenceReport report = PlanReferenceOnMap(request);
  PrintLoaded(report.map);
  WriteReferenceDirectory(args.out, report, args.force);
  if (!report.ok()) {
    std::cerr << "eva: " << report.plan.astar.message << "\n";
    return 1;
  }
  PrintLines("eva: ", report.Text() + "; wrote " + args.out + "/");
  return 0;
}

}  // namespace

void AddPlanReference(CLI::App* parent, int* exit_code) {
  auto* cmd =
      parent->add_subcommand("reference", "A* guide path and Low-level MPC reference trajectory");
  auto args = std::make_shared<ReferenceArguments>();
  ReferencePlannerOptions& o = args->planner;
  args->map.Register(cmd, /*positional=*/false);
  args->map.RegisterMargin(cmd);
  cmd->add_option("--scenario", args->scenario, "Scenario YAML (map, bounds, start, goal)");
  cmd->add_option("--start", args->start, "Start X Y Z (metres)")->expected(3);
  cmd->add_option("--goal", args->goal, "Goal X Y Z (metres)")->expected(3);
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_option("--clearance", o.astar.clearance_m, "A*: minimum ESDF of a voxel (m)")
      ->capture_default_str();
  cmd->add_option("--height-band", args->height_band, "A*: MIN_Z MAX_Z of voxel centres")
      ->expected(2);
  cmd->add_option("--heuristic-weight", o.astar.heuristic_weight,
                  "A*: weight of the heuristic (1: shortest path; above: faster, longer)")
      ->capture_default_str();
  cmd->add_option("--max-expansions", o.astar.max_expansions, "A*: node expansion limit")
      ->capture_default_str();
  cmd->add_option("--speed", o.reference_speed_mps, "Reference speed (m/s): guide spacing / dt")
      ->capture_default_str();
  cmd->add_option("--local-range", o.local_range_m,
                  "Crop the guide at +- this many metres in x, y from the start (0: whole way)")
      ->capture_default_str();
  cmd->add_option("--dt", o.mpc.dt_s, "Low-level MPC step (s)")->capture_default_str();
  cmd->add_option("--similarity-weight", o.mpc.similarity_weight, "kappa_1")->capture_default_str();
  cmd->add_option("--collision-weight", o.mpc.collision_weight, "kappa_2")->capture_default_str();
  cmd->add_option("--smoothness-weight", o.mpc.smoothness_weight, "kappa_3")->capture_default_str();
  cmd->add_option("--c-thr", o.mpc.collision_threshold_m, "Collision threshold c_thr (m)")
      ->capture_default_str();
  cmd->add_option("--interp", args->interpolation, "ESDF interpolation: tricubic or trilinear")
      ->capture_default_str();
  cmd->add_flag("--force", args->force, "Overwrite existing results in the output folder");
  cmd->callback([args, exit_code] { *exit_code = Run(*args); });
}

}  // namespace eva::cli
