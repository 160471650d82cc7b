// Suite: a grid of flights for ablations and regression benchmarks, as YAML.
//
//   name: forest
//   seeds: 3                       # runs per scenario and variant (seeds 1..N)
//   scenarios:
//     - name: forest-0.16
//       generator: {kind: forest, density: 0.16, size: [40, 5, 3]}
//       sensing: range             # full | range
//       vehicle: quadrotor         # ideal | quadrotor
//       noise: {position_m: 0.02, velocity_mps: 0.05}
//       config: {flight: {max_flight_time_s: 60}}   # planner configuration
//       paper_flight_time_s: {eva: 25.02, sddm: 29.50}  # per variant, for the table
//     - name: lab
//       map: ../../maps/kr_indoor_lab.pcd           # relative to this file
//       start: [1, 1, 1]
//       goal: [6, 12, 1]
//   variants:
//     - {name: eva}
//     - {name: no-easa, config: {mpcc: {use_easa: false}}}
//   logs:                          # optional: logs eva bench checks
//     - {name: euroc, path: ../logs/euroc_V102_groundtruth.csv}
//     - {name: rotors, path: ../logs/rotors_waypoint_example.bag, topic: /ground_truth/pose}
//
// A generated scenario draws its map with the run's seed (so each seed is
// another forest, as the paper's "many seeds"); the seed also seeds the
// vehicle's noise. A run's options: the defaults, then the scenario's
// sensing, vehicle and noise, its config, then the variant's config
// (flight_config.h). Every error names the file, the field and its line.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "eva/map/map_generators.h"
#include "eva/map/occupancy_grid.h"
#include "eva/sim/flight.h"

namespace eva {

struct SuiteScenario {
  std::string name;
  std::optional<MapKind> generator;  // Else a map file.
  MapGeneratorOptions generator_options;
  std::string map_path;  // Resolved against the suite's folder.
  std::optional<Eigen::AlignedBox3d> bounds;
  std::optional<double> resolution_m;
  std::optional<Eigen::Vector3d> start_m, goal_m;  // Required with a map file.
  FlightOptions options;  // Defaults with the scenario's fields and config.
  std::map<std::string, double> paper_flight_time_s;  // Variant -> published time (s).
};

struct SuiteVariant {
  std::string name;
  std::string config_yaml;  // As written (Planner Arena shows it).
};

struct SuiteLog {
  std::string name;
  std::string path;  // Resolved against the suite's folder.
  std::string format = "auto";
  std::string topic;
};

struct Suite {
  std::string name;
  std::string source_path;
  std::string text;  // The file's bytes (a run directory keeps a copy).
  int seeds = 3;
  std::vector<SuiteScenario> scenarios;
  std::vector<SuiteVariant> variants;
  std::vector<SuiteLog> logs;
};

Suite ReadSuite(const std::string& path);

struct SuiteRun {
  int index = 0;  // Position in the full grid: scenario-major, then variant, then seed.
  int scenario = 0, variant = 0;
  uint32_t seed = 1;
};

// The grid (scenario x variant x seed 1..seeds), restricted to the named
// variants when `variants` is not empty (throws eva::Error for an unknown
// name), then to shard K of N (1-based: runs whose index % N == K - 1).
std::vector<SuiteRun> SuiteRuns(const Suite& suite, int seeds,
                                const std::vector<std::string>& variants, int shard_k = 1,
                                int shard_n = 1);

// The world of a run: the true map (not inflated), start and goal.
struct SuiteWorld {
  OccupancyGrid map;
  Eigen::Vector3d start_m, goal_m;
};

// Makes the worlds of a suite's runs: generated maps drawn with the run's
// seed, map files loaded once and shared by every run (thread-safe).
class SuiteWorlds {
 public:
  explicit SuiteWorlds(const Suite& suite) : suite_(&suite) {}
  SuiteWorld Make(const SuiteRun& run);

 private:
  const Suite* suite_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const OccupancyGrid>> files_;
};
FlightOptions SuiteRunOptions(const Suite& suite, const SuiteRun& run);

}  // namespace eva
