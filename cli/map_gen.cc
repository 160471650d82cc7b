// eva map gen forest|gate|ring|gap|room|band --out FILE.pcd: a seeded benchmark world,
// written as FILE.pcd and its scenario FILE.yaml.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/map/map_generators.h"
#include "eva/map/pcd_io.h"

namespace eva::cli {
namespace {

struct GenArguments {
  std::string kind;
  MapGeneratorOptions options;
  std::vector<double> size, radius, start, goal;
  std::string out;
  bool force = false;
};

Eigen::Vector3d Vector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

void Run(GenArguments args) {
  const MapKind kind = ParseMapKind(args.kind);
  MapGeneratorOptions& o = args.options;
  if (!args.size.empty()) o.size_m = Vector3(args.size);
  if (!args.start.empty()) o.start_m = Vector3(args.start);
  if (!args.goal.empty()) o.goal_m = Vector3(args.goal);
  if (!args.radius.empty()) {
    o.min_radius_m = args.radius[0];
    o.max_radius_m = args.radius[1];
  }
  namespace fs = std::filesystem;
  if (fs::path(args.out).extension() != ".pcd")
    throw Error(args.out + ": the output must be a .pcd file");
  const std::string yaml = fs::path(args.out).replace_extension(".yaml").string();
  CheckOutputPath(args.out, args.force);
  CheckOutputPath(yaml, args.force);

  const GeneratedMap map = GenerateMap(kind, o, fs::path(args.out).filename().string());
  WritePcdPoints(args.out, map.points, args.force);
  WriteFileAtomically(yaml, args.force, ScenarioToYaml(map.scenario));
  std::cerr << "eva: wrote " << args.out << " (" << map.points.size() << " points, "
            << map.obstacles << " obstacles) and " << yaml << "\n";
}

}  // namespace

void AddMapGen(CLI::App* parent) {
  auto* cmd = parent->add_subcommand("gen", "Generate a seeded benchmark world (PCD + scenario)");
  auto args = std::make_shared<GenArguments>();
  MapGeneratorOptions& o = args->options;
  cmd->add_option("kind", args->kind, "forest, gate, ring, gap, room or band")->required();
  cmd->add_option("--out", args->out, "Output .pcd (the scenario goes beside it as .yaml)")
      ->required();
  cmd->add_option("--size", args->size, "World size X Y Z in metres (default 40 5 3)")->expected(3);
  cmd->add_option("--seed", o.seed, "Random seed")->capture_default_str();
  cmd->add_option("--resolution", o.resolution_m, "Lattice spacing of the points (metres)")
      ->capture_default_str();
  cmd->add_option("--start", args->start, "Start X Y Z (default 1 m inside the -x end)")
      ->expected(3);
  cmd->add_option("--goal", args->goal, "Goal X Y Z (default 1 m inside the +x end)")->expected(3);
  cmd->add_option("--density", o.density_per_m2, "forest, band: pillars per m^2")
      ->capture_default_str();
  cmd->add_option("--radius", args->radius, "forest, band: pillar radius MIN MAX (metres)")
      ->expected(2);
  cmd->add_option("--min-gap", o.min_gap_m, "forest: free space between pillars (m)")
      ->capture_default_str();
  cmd->add_option("--clear-radius", o.clear_radius_m,
                  "forest: clear zone around start and goal (m)")
      ->capture_default_str();
  cmd->add_option("--gate-width", o.gate_width_m, "gate: opening width (m)")->capture_default_str();
  cmd->add_option("--gate-height", o.gate_height_m, "gate: opening height (m)")
      ->capture_default_str();
  cmd->add_option("--ring-radius", o.ring_radius_m, "ring: radius to the tube centre (m)")
      ->capture_default_str();
  cmd->add_option("--gap-width", o.gap_width_m, "gap: width of the gap (m)")->capture_default_str();
  cmd->add_option("--length", o.route_length_m, "band: length of the straight route (m)")
      ->capture_default_str();
  cmd->add_option("--heading", o.route_heading_deg,
                  "band: the route's direction (degrees from +x towards +y)")
      ->capture_default_str();
  cmd->add_option("--band-width", o.band_width_m, "band: width of the pillar band (m)")
      ->capture_default_str();
  cmd->add_option("--lane-width", o.lane_width_m,
                  "band: width of the lane kept clear along the route (m)")
      ->capture_default_str();
  cmd->add_flag("--force", args->force, "Overwrite existing output files");
  cmd->callback([args] { Run(*args); });
}

}  // namespace eva::cli
