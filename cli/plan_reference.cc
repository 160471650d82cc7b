// eva plan reference: A* guide path and Low-level MPC reference on a map.
//   eva plan reference --map MAP (--scenario S.yaml | --start X Y Z --goal X Y Z) --out DIR
// Writes DIR/guide.csv, DIR/reference.csv, DIR/summary.json and a picture,
// DIR/reference.png. Exit 2 when
// the start or goal is outside the map or blocked, 1 when no path exists.
#include <algorithm>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/map/esdf_slice_image.h"
#include "eva/plan/reference_planner.h"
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

std::string GuideCsv(const GuidePath& guide) {
  std::ostringstream s;
  s.precision(9);
  s << "i,x,y,z\n";
  for (size_t i = 0; i < guide.points.size(); ++i) {
    const auto& p = guide.points[i];
    s << i << "," << p.x() << "," << p.y() << "," << p.z() << "\n";
  }
  return s.str();
}

std::string ReferenceCsv(const ReferenceTrajectory& r, const EsdfInterpolator& esdf) {
  std::ostringstream s;
  s.precision(9);
  s << "theta,x,y,z,dx,dy,dz,distance\n";
  for (int i = 0; i <= r.horizon(); ++i) {
    const double theta = i * r.dt_s();
    const Eigen::Vector3d p = r.knots()[i];
    // The input that brought the model to knot i (the first knot: the next one).
    const Eigen::Vector3d d = r.Derivative(i == 0 ? 0.0 : theta - 0.5 * r.dt_s());
    s << theta << "," << p.x() << "," << p.y() << "," << p.z() << "," << d.x() << "," << d.y()
      << "," << d.z() << "," << esdf.Distance(p) << "\n";
  }
  return s.str();
}

int Run(ReferenceArguments args) {
  Eigen::Vector3d start, goal;
  MapArguments map_args = args.map;
  if (!args.scenario.empty()) {
    const Scenario scenario = ReadScenario(args.scenario);
    if (map_args.path.empty()) map_args.path = args.scenario;
    start = scenario.start_m;
    goal = scenario.goal_m;
  } else if (map_args.path.empty()) {
    throw Error("give --map MAP or --scenario S.yaml");
  }
  if (!args.start.empty()) start = {args.start[0], args.start[1], args.start[2]};
  if (!args.goal.empty()) goal = {args.goal[0], args.goal[1], args.goal[2]};
  if (args.scenario.empty() && (args.start.empty() || args.goal.empty())) {
    throw Error("give --start X Y Z and --goal X Y Z, or --scenario S.yaml");
  }
  if (!start.allFinite()) throw Error("--start must be three finite numbers");
  if (!goal.allFinite()) throw Error("--goal must be three finite numbers");
  if (args.height_band.size() == 2) {
    args.planner.astar.min_z_m = args.height_band[0];
    args.planner.astar.max_z_m = args.height_band[1];
  }
  args.planner.interpolation = ParseInterpolation(args.interpolation);
  std::string error;
  if (!args.planner.IsValid(&error)) throw Error(error);
  const std::vector<std::string> files = {"guide.csv", "reference.csv", "summary.json",
                                          "reference.png"};
  CheckOutputDirectory(args.out, files, args.force);

  const MapWithField m = LoadMapWithField(map_args, {start, goal});
  const ReferencePlan plan = PlanReference(m.esdf, start, goal, args.planner);
  const AStarStatus status = plan.astar.status;
  if (status == AStarStatus::kStartOutsideMap || status == AStarStatus::kGoalOutsideMap ||
      status == AStarStatus::kStartBlocked || status == AStarStatus::kGoalBlocked) {
    throw Error(plan.astar.message);
  }

  nlohmann::json j;
  j["map"] = m.map.summary.path;
  j["map_bounds"] = MapBoundsJson(m.map);
  j["start"] = Vec3Json(start);
  j["goal"] = Vec3Json(goal);
  j["astar"] = {{"status", AStarStatusName(status)},
                {"message", plan.astar.message},
                {"expansions", plan.astar.expansions},
                {"time_ms", plan.astar.time_ms},
                {"cells", plan.cells.size()},
                {"path_length_m", plan.astar.path_length_m},
                {"clearance_m", args.planner.astar.clearance_m}};
  CreateOutputDirectory(args.out);
  const std::string dir = args.out + "/";
  if (!plan.ok()) {
    WriteFileAtomically(dir + "summary.json", args.force, j.dump(2) + "\n");
    std::cerr << "eva: " << plan.astar.message << "\n";
    return 1;
  }
  const EsdfInterpolator interp(m.esdf, args.planner.interpolation);
  j["guide"] = {{"points", plan.guide.points.size()},
                {"vertices", plan.guide.vertices.size()},
                {"length_m", plan.guide.length_m},
                {"min_clearance_m", plan.guide_min_clearance_m}};
  j["reference_clearance"] = {{"required_m", args.planner.reference_clearance_m},
                              {"reached", plan.clearance_reached},
                              {"retries", plan.clearance_retries}};
  j["reference"] = {{"horizon", plan.reference.horizon()},
                    {"dt_s", plan.reference.dt_s()},
                    {"duration_s", plan.reference.duration_s()},
                    {"length_m", plan.reference.LengthM()},
                    {"min_clearance_m", plan.reference_min_clearance_m}};
  j["low_level_mpc"] = {{"iterations", plan.mpc.iterations},
                        {"initial_cost", plan.mpc.initial_cost},
                        {"final_cost", plan.mpc.final_cost},
                        {"similarity_cost", plan.mpc.similarity_cost},
                        {"collision_cost", plan.mpc.collision_cost},
                        {"smoothness_cost", plan.mpc.smoothness_cost},
                        {"termination", plan.mpc.termination},
                        {"converged", plan.mpc.converged},
                        {"time_ms", plan.mpc.solve_ms}};
  j["total_ms"] = plan.total_ms;
  WriteFileAtomically(dir + "guide.csv", args.force, GuideCsv(plan.guide));
  WriteFileAtomically(dir + "reference.csv", args.force, ReferenceCsv(plan.reference, interp));
  WriteFileAtomically(dir + "summary.json", args.force, j.dump(2) + "\n");
  // A picture: the ESDF at the start's height with the guide and the reference.
  SliceImageOptions picture;
  picture.z_m =
      std::clamp(start.z(), m.esdf.spec().origin_m.z(), m.esdf.spec().MaxCorner().z() - 1e-6);
  picture.max_distance_m = 2.0;
  picture.overlays.push_back({plan.guide.points, {0, 220, 255}, "guide (A*)"});
  picture.overlays.push_back({plan.reference.knots(), {230, 30, 30}, "reference (Low-level MPC)"});
  RenderEsdfSlice(m.esdf, picture).WritePng(dir + "reference.png", args.force);
  std::cerr.precision(3);
  std::cerr << "eva: A* " << plan.astar.expansions << " expansions in " << plan.astar.time_ms
            << " ms, guide " << plan.guide.length_m << " m (" << plan.guide.points.size()
            << " points), min clearance " << plan.guide_min_clearance_m << " m\n"
            << "eva: " << plan.mpc.BriefReport() << "\n"
            << "eva: reference " << plan.reference.LengthM() << " m over "
            << plan.reference.duration_s() << " s, min clearance " << plan.reference_min_clearance_m
            << " m; wrote " << args.out << "/\n";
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
