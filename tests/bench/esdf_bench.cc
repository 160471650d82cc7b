// ESDF build and query speed, with OctoMap's DynamicEDT3D building the same
// grids in the same run as the reference.
//
//   build/tests/bench/esdf_bench
//
// Grids: the paper's 40 x 5 x 3 m forest (0.16 pillars/m^2) at 0.1 m, 600k
// voxels, and maps/kr_forest_70.pcd at 0.1 m, 3.2M voxels, both inflated by
// 0.1 m. eva computes the signed field (two exact transforms); DynamicEDT3D
// computes the unsigned distance (initializeMap + update, no distance limit).
// After the runs the program prints Mvoxels/s of both and their ratio.
#include <benchmark/benchmark.h>
#include <dynamicEDT3D/dynamicEDT3D.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>

#include "eva/map/esdf.h"
#include "eva/map/esdf_interpolator.h"
#include "eva/map/map_generators.h"
#include "eva/map/map_loader.h"

namespace {

const eva::OccupancyGrid& Grid(const std::string& name) {
  static std::map<std::string, eva::OccupancyGrid> grids;
  auto it = grids.find(name);
  if (it != grids.end()) return it->second;
  eva::OccupancyGrid grid;
  if (name == "forest") {
    grid = eva::GeneratedMapGrid(eva::GenerateMap(eva::MapKind::kForest, {}, "forest.pcd"));
  } else {
    grid = eva::LoadMap(std::string(EVA_SOURCE_DIR) + "/maps/kr_forest_70.pcd").grid;
  }
  return grids.emplace(name, std::move(grid)).first->second;
}

void SetVoxelCounters(benchmark::State& state, const eva::OccupancyGrid& grid) {
  state.counters["Mvoxels/s"] =
      benchmark::Counter(static_cast<double>(grid.spec().NumVoxels()) / 1e6,
                         benchmark::Counter::kIsIterationInvariantRate);
}

void BM_EvaSignedEsdf(benchmark::State& state, const std::string& name) {
  const eva::OccupancyGrid& grid = Grid(name);
  for (auto _ : state) {
    eva::Esdf esdf = eva::Esdf::Compute(grid);
    benchmark::DoNotOptimize(esdf.values().data());
  }
  SetVoxelCounters(state, grid);
}

void BM_DynamicEdt3d(benchmark::State& state, const std::string& name) {
  const eva::OccupancyGrid& grid = Grid(name);
  const Eigen::Vector3i d = grid.spec().dims;
  // DynamicEDT3D takes bool*** indexed [x][y][z], allocated level by level
  // with new[] (its destructor deletes them).
  const auto make_map = [&] {
    bool*** map = new bool**[d.x()];
    for (int x = 0; x < d.x(); ++x) {
      map[x] = new bool*[d.y()];
      for (int y = 0; y < d.y(); ++y) {
        map[x][y] = new bool[d.z()];
        for (int z = 0; z < d.z(); ++z) map[x][y][z] = grid.IsOccupied(Eigen::Vector3i(x, y, z));
      }
    }
    return map;
  };
  const int max_squared = d.squaredNorm() + 1;
  for (auto _ : state) {
    state.PauseTiming();
    bool*** map = make_map();
    state.ResumeTiming();
    DynamicEDT3D edt(max_squared);
    edt.initializeMap(d.x(), d.y(), d.z(), map);
    edt.update(true);
    benchmark::DoNotOptimize(edt.getDistance(d.x() / 2, d.y() / 2, d.z() / 2));
  }
  SetVoxelCounters(state, grid);
}

// Queries at 4096 points, either scattered uniformly over the forest (each
// query touches cold memory) or along a path with 5 cm steps, as the points of
// a planning horizon are; with the gradient and Hessian, or the value alone
// (EsdfInterpolator::Distance); or with both, 16 points at a time
// (EsdfInterpolator::EvaluateMany; the time is per 16, items/s per point).
void BM_Query(benchmark::State& state, eva::Interpolation interpolation, bool along_path,
              bool value_only = false, int batch = 0) {
  const eva::OccupancyGrid& grid = Grid("forest");
  const eva::Esdf esdf = eva::Esdf::Compute(grid);
  const eva::EsdfInterpolator interp(esdf, interpolation);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> ux(-19.5, 19.5), uy(-2.3, 2.3), uz(0.2, 2.8);
  std::vector<Eigen::Vector3d> points(4096);
  for (size_t k = 0; k < points.size(); ++k) {
    points[k] = along_path ? Eigen::Vector3d(-19.5 + 0.05 * (k % 780), std::sin(0.01 * k),
                                             1.0 + 0.3 * std::cos(0.013 * k))
                           : Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
  }
  size_t i = 0;
  if (batch > 0) {  // EvaluateMany, `batch` points at a time.
    std::vector<eva::DistanceSample> samples(batch);
    for (auto _ : state) {
      interp.EvaluateMany(points.data() + (i & 4095), batch, HUGE_VAL, samples.data());
      benchmark::DoNotOptimize(samples.data());
      i += batch;
    }
    state.SetItemsProcessed(state.iterations() * batch);
    return;
  }
  if (value_only) {
    for (auto _ : state) benchmark::DoNotOptimize(interp.Distance(points[i++ & 4095]));
    return;
  }
  for (auto _ : state) {
    const eva::DistanceSample s = interp.Evaluate(points[i++ & 4095]);
    benchmark::DoNotOptimize(s);
  }
}

// Records each benchmark's time per iteration for the ratio printed at the end.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      seconds_[r.benchmark_name()] =
          r.GetAdjustedRealTime() / benchmark::GetTimeUnitMultiplier(r.time_unit);
    }
    ConsoleReporter::ReportRuns(runs);
  }
  double Seconds(const std::string& name) const {
    auto it = seconds_.find(name);
    return it == seconds_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> seconds_;
};

}  // namespace

BENCHMARK_CAPTURE(BM_EvaSignedEsdf, forest, std::string("forest"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DynamicEdt3d, forest, std::string("forest"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_EvaSignedEsdf, kr_forest_70, std::string("kr_forest_70"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DynamicEdt3d, kr_forest_70, std::string("kr_forest_70"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Query, tricubic_with_hessian_along_path, eva::Interpolation::kTricubic, true);
BENCHMARK_CAPTURE(BM_Query, tricubic_with_hessian_scattered, eva::Interpolation::kTricubic, false);
BENCHMARK_CAPTURE(BM_Query, tricubic_with_hessian_16_along_path, eva::Interpolation::kTricubic,
                  true, false, 16);
BENCHMARK_CAPTURE(BM_Query, tricubic_with_hessian_16_scattered, eva::Interpolation::kTricubic,
                  false, false, 16);
BENCHMARK_CAPTURE(BM_Query, tricubic_value_along_path, eva::Interpolation::kTricubic, true, true);
BENCHMARK_CAPTURE(BM_Query, tricubic_value_scattered, eva::Interpolation::kTricubic, false, true);
BENCHMARK_CAPTURE(BM_Query, trilinear_along_path, eva::Interpolation::kTrilinear, true);
BENCHMARK_CAPTURE(BM_Query, trilinear_scattered, eva::Interpolation::kTrilinear, false);
// The `original` profile's field (the released code's diagonal Hessian).
BENCHMARK_CAPTURE(BM_Query, trilinear_fd_along_path, eva::Interpolation::kTrilinearDiagonalHessian,
                  true);
BENCHMARK_CAPTURE(BM_Query, trilinear_fd_scattered, eva::Interpolation::kTrilinearDiagonalHessian,
                  false);
BENCHMARK_CAPTURE(BM_Query, trilinear_fd_16_along_path,
                  eva::Interpolation::kTrilinearDiagonalHessian, true, false, 16);
BENCHMARK_CAPTURE(BM_Query, trilinear_fd_16_scattered,
                  eva::Interpolation::kTrilinearDiagonalHessian, false, false, 16);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  for (const std::string name : {"forest", "kr_forest_70"}) {
    const double eva_s = reporter.Seconds("BM_EvaSignedEsdf/" + name);
    const double edt_s = reporter.Seconds("BM_DynamicEdt3d/" + name);
    if (eva_s <= 0.0 || edt_s <= 0.0) continue;
    const double voxels = static_cast<double>(Grid(name).spec().NumVoxels());
    std::printf(
        "%-13s eva signed %6.1f Mvoxels/s, DynamicEDT3D unsigned %6.1f Mvoxels/s: eva is %.1fx "
        "faster\n",
        name.c_str(), voxels / eva_s / 1e6, voxels / edt_s / 1e6, edt_s / eva_s);
  }
  benchmark::Shutdown();
  return 0;
}
