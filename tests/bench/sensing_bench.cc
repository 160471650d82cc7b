// Range sensing speed along real flight paths: the poses of one range-sensing
// quadrotor flight across the paper's 40 x 5 m forest (seed 1) per density,
// sensed again one by one by a fresh Sensor (the known map, its inflation
// and the ESDF update of every step; construction not timed).
//
//   build/tests/bench/sensing_bench
//
// Counters: the time per sensing step (s, with SI prefixes), and the true
// obstacle voxels revealed per step (what changed, which the cost should
// follow). With unknown_is_occupied the local field is updated as well.
#include <benchmark/benchmark.h>

#include <map>
#include <utility>
#include <vector>

#include "eva/map/map_generators.h"
#include "eva/sim/flight.h"

namespace {

struct Pose {
  Eigen::Vector3d position_m;
  double heading_rad;
};

struct Scene {
  eva::OccupancyGrid truth;
  std::vector<Pose> poses;  // One per sensing period of the flight.
};

const Scene& SceneOf(double density) {
  static std::map<double, Scene> scenes;
  auto it = scenes.find(density);
  if (it != scenes.end()) return it->second;
  eva::MapGeneratorOptions g;
  g.density_per_m2 = density;
  g.seed = 1;
  const eva::GeneratedMap map = eva::GenerateMap(eva::MapKind::kForest, g, "forest.pcd");
  Scene scene;
  scene.truth = eva::GeneratedMapGrid(map, 0.0);
  eva::FlightOptions o;
  o.vehicle = eva::VehicleKind::kQuadrotor;
  o.sensing.mode = eva::SensingMode::kRange;
  const eva::FlightLog log = eva::Fly(scene.truth, map.scenario.start_m, map.scenario.goal_m, o);
  double next_t = 0.0;
  for (const eva::TrajectorySample& s : log.flown.samples) {
    if (s.t_s + 1e-9 < next_t) continue;
    next_t += o.sensing.period_s;
    scene.poses.push_back({s.position_m, eva::YawOf(s.orientation)});
  }
  return scenes.emplace(density, std::move(scene)).first->second;
}

void BM_SensingAlongFlight(benchmark::State& state) {
  const double density = static_cast<double>(state.range(0)) / 100.0;
  const Scene& scene = SceneOf(density);
  eva::SensingOptions o;
  o.mode = eva::SensingMode::kRange;
  o.unknown_is_occupied = state.range(1) != 0;
  int64_t revealed = 0;
  for (auto _ : state) {
    state.PauseTiming();
    eva::Sensor sensor(scene.truth, o);
    revealed = 0;
    state.ResumeTiming();
    for (const Pose& pose : scene.poses) {
      revealed += sensor.Sense(pose.position_m, pose.heading_rad).revealed_voxels;
    }
    benchmark::DoNotOptimize(sensor.known_esdf().values().data());
  }
  const double steps = static_cast<double>(scene.poses.size());
  state.counters["per_step"] =
      benchmark::Counter(steps * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["steps"] = steps;
  state.counters["revealed_per_step"] = static_cast<double>(revealed) / steps;
}
BENCHMARK(BM_SensingAlongFlight)
    ->ArgsProduct({{4, 16, 28, 40}, {0, 1}})
    ->ArgNames({"density_pct", "unknown_occupied"})
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
