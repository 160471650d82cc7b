#include "eva/map/map_generators.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "band_world.h"
#include "eva/common/atomic_file.h"
#include "eva/common/error.h"
#include "eva/map/esdf.h"
#include "eva/map/esdf_interpolator.h"
#include "eva/map/map_loader.h"
#include "eva/map/pcd_io.h"
#include "test_util.h"

namespace eva {
namespace {

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes the map and its scenario as `eva map gen` does, returns the YAML path.
std::string WriteMap(const std::string& dir, const std::string& name, MapKind kind,
                     const MapGeneratorOptions& o) {
  const GeneratedMap map = GenerateMap(kind, o, name + ".pcd");
  WritePcdPoints(dir + "/" + name + ".pcd", map.points, true);
  WriteFileAtomically(dir + "/" + name + ".yaml", true, ScenarioToYaml(map.scenario));
  return dir + "/" + name + ".yaml";
}

// Connected components (8-connected) of occupied voxels in the layer at z.
int ComponentsAtHeight(const OccupancyGrid& grid, double z) {
  const GridSpec& s = grid.spec();
  const int k = s.VoxelOf(Eigen::Vector3d(0, 0, z)).z();
  std::vector<int> label(static_cast<size_t>(s.dims.x()) * s.dims.y(), 0);
  int count = 0;
  for (int j = 0; j < s.dims.y(); ++j)
    for (int i = 0; i < s.dims.x(); ++i) {
      if (!grid.IsOccupied({i, j, k}) || label[j * s.dims.x() + i]) continue;
      ++count;
      std::vector<Eigen::Vector2i> stack = {{i, j}};
      label[j * s.dims.x() + i] = count;
      while (!stack.empty()) {
        const Eigen::Vector2i c = stack.back();
        stack.pop_back();
        for (int dj = -1; dj <= 1; ++dj)
          for (int di = -1; di <= 1; ++di) {
            const int x = c.x() + di, y = c.y() + dj;
            if (x < 0 || y < 0 || x >= s.dims.x() || y >= s.dims.y()) continue;
            if (!grid.IsOccupied({x, y, k}) || label[y * s.dims.x() + x]) continue;
            label[y * s.dims.x() + x] = count;
            stack.push_back({x, y});
          }
      }
    }
  return count;
}

MapLoadOptions NoInflation() {
  MapLoadOptions o;
  o.inflation_radius_m = 0.0;
  return o;
}

TEST(MapGeneratorsTest, SameSeedGivesIdenticalFilesOtherSeedsDiffer) {
  const std::string dir = test::ScratchDir("gen_seed");
  MapGeneratorOptions o;
  o.seed = 42;
  WriteMap(dir, "a", MapKind::kForest, o);
  WriteMap(dir, "b", MapKind::kForest, o);
  o.seed = 43;
  WriteMap(dir, "c", MapKind::kForest, o);
  EXPECT_EQ(ReadBytes(dir + "/a.pcd"), ReadBytes(dir + "/b.pcd"));
  EXPECT_NE(ReadBytes(dir + "/a.pcd"), ReadBytes(dir + "/c.pcd"));
  const std::string a = ReadBytes(dir + "/a.yaml");
  EXPECT_EQ(a.substr(a.find("\nbounds:")), ReadBytes(dir + "/b.yaml").substr(a.find("\nbounds:")));
}

TEST(MapGeneratorsTest, ForestDensityMatchesTheRequestAndStartGoalAreClear) {
  const std::string dir = test::ScratchDir("gen_density");
  for (double density : {0.04, 0.16, 0.28, 0.40}) {
    for (uint32_t seed : {1u, 2u}) {
      MapGeneratorOptions o;
      o.density_per_m2 = density;
      o.seed = seed;
      const std::string yaml = WriteMap(dir, "f", MapKind::kForest, o);
      const LoadedMap m = LoadMap(yaml, NoInflation());
      const int expected = static_cast<int>(std::lround(density * 40 * 5));
      EXPECT_EQ(ComponentsAtHeight(m.grid, 1.5), expected) << density << " seed " << seed;
      const Esdf esdf = Esdf::Compute(m.grid);
      const EsdfInterpolator interp(esdf);
      EXPECT_GT(interp.Distance(m.scenario->start_m), o.clear_radius_m - 0.1);
      EXPECT_GT(interp.Distance(m.scenario->goal_m), o.clear_radius_m - 0.1);
      EXPECT_EQ(m.scenario->start_m, Eigen::Vector3d(-19, 0, 1));
      EXPECT_EQ(m.scenario->goal_m, Eigen::Vector3d(19, 0, 1));
    }
  }
}

TEST(MapGeneratorsTest, PillarsAreFullHeightCylindersOfTheRequestedRadii) {
  MapGeneratorOptions o;
  o.density_per_m2 = 0.04;
  o.min_radius_m = 0.3;
  o.max_radius_m = 0.3;
  const GeneratedMap map = GenerateMap(MapKind::kForest, o, "f.pcd");
  // Each pillar of radius 0.3 m covers the voxel centres within 0.3 m of its
  // axis in every one of the 30 layers: 30 x (28 +- a few) points each.
  const double per_pillar = static_cast<double>(map.points.size()) / (map.obstacles * 30.0);
  EXPECT_NEAR(per_pillar, M_PI * 0.3 * 0.3 / 0.01, 4.0);
  EXPECT_EQ(map.points.size() % 30, 0u);
}

TEST(MapGeneratorsTest, GateRingAndGapHaveTheirOpenings) {
  const std::string dir = test::ScratchDir("gen_shapes");
  MapGeneratorOptions o;
  {
    const LoadedMap m = LoadMap(WriteMap(dir, "gate", MapKind::kGate, o), NoInflation());
    const GridSpec& g = m.grid.spec();
    EXPECT_FALSE(m.grid.IsOccupied(g.VoxelOf({0.0, 0.0, 1.0})));   // The opening.
    EXPECT_TRUE(m.grid.IsOccupied(g.VoxelOf({0.0, 0.0, 2.5})));    // Above it.
    EXPECT_TRUE(m.grid.IsOccupied(g.VoxelOf({0.0, 1.0, 1.0})));    // Beside it.
    EXPECT_FALSE(m.grid.IsOccupied(g.VoxelOf({0.0, 0.45, 1.0})));  // Width 1 m.
    EXPECT_TRUE(m.grid.IsOccupied(g.VoxelOf({0.0, 0.55, 1.0})));
  }
  {
    const LoadedMap m = LoadMap(WriteMap(dir, "ring", MapKind::kRing, o), NoInflation());
    const GridSpec& g = m.grid.spec();
    EXPECT_FALSE(m.grid.IsOccupied(g.VoxelOf({0.0, 0.0, 1.0})));  // Centre of the ring.
    EXPECT_TRUE(m.grid.IsOccupied(g.VoxelOf({0.0, 0.8, 1.0})));   // The tube.
    EXPECT_TRUE(m.grid.IsOccupied(g.VoxelOf({0.0, 0.0, 1.8})));
  }
  {
    const LoadedMap m = LoadMap(WriteMap(dir, "gap", MapKind::kGap, o), NoInflation());
    const GridSpec& g = m.grid.spec();
    EXPECT_TRUE(m.grid.IsOccupied(g.VoxelOf({0.0, 0.0, 1.0})));   // Wall on the centre line.
    EXPECT_FALSE(m.grid.IsOccupied(g.VoxelOf({0.0, 1.0, 1.0})));  // The gap.
    EXPECT_TRUE(m.grid.IsOccupied(g.VoxelOf({2.0, 1.0, 1.0})));   // The block behind it.
  }
}

// The band: its pillars in the band and out of the lane, apart by the gap,
// as many as the density asks, on the route the heading gives; loading its
// files gives its points back, voxel for voxel.
TEST(MapGeneratorsTest, BandPillarsFollowTheRouteOutsideItsLane) {
  MapGeneratorOptions o = test::Band(120.0, 30.0, 12.0, 0.05, 4, /*lane_m=*/3.0);
  const GeneratedMap map = GenerateMap(MapKind::kBand, o, "band.pcd");
  EXPECT_EQ(map.obstacles, 72);  // round(0.05 x 120 x 12)
  const Scenario& s = map.scenario;
  const Eigen::Vector2d along(std::cos(M_PI / 6), std::sin(M_PI / 6)),
      across(-along.y(), along.x());
  EXPECT_NEAR((s.goal_m - s.start_m).norm(), 120.0, 1e-9);
  EXPECT_NEAR((s.goal_m - s.start_m).head<2>().normalized().dot(along), 1.0, 1e-12);
  ASSERT_FALSE(map.points.empty());
  for (const Eigen::Vector3d& p : map.points) {
    const Eigen::Vector2d d = p.head<2>() - s.start_m.head<2>();
    const double u = d.dot(along), v = d.dot(across);
    ASSERT_GE(std::abs(v), 1.5) << "a point in the lane";
    ASSERT_LE(std::abs(v), 6.0 + 1e-9) << "a point outside the band";
    ASSERT_GE(u, -o.max_radius_m - 1e-9);
    ASSERT_LE(u, 120.0 + o.max_radius_m + 1e-9);
    ASSERT_TRUE(s.bounds->contains(p));
  }
  // Same seed, same points; another seed, others.
  EXPECT_EQ(GenerateMap(MapKind::kBand, o, "band.pcd").points, map.points);
  o.seed = 5;
  EXPECT_NE(GenerateMap(MapKind::kBand, o, "band.pcd").points, map.points);
  // Its files load to its points: one voxel each, the lattice the bounds align.
  o.seed = 4;
  const std::string dir = test::ScratchDir("band");
  MapLoadOptions load;
  load.inflation_radius_m = 0.0;
  const LoadedMap loaded = LoadMap(WriteMap(dir, "band", MapKind::kBand, o), load);
  ASSERT_TRUE(loaded.sparse.has_value());  // 120 m of route: a sparse map.
  EXPECT_EQ(loaded.sparse->CountOccupied(), static_cast<int64_t>(map.points.size()));
  for (const Eigen::Vector3d& p : map.points)
    EXPECT_TRUE(loaded.sparse->IsOccupied(loaded.spec().VoxelOf(p)));
}

TEST(MapGeneratorsTest, InvalidOptionsAreRefused) {
  MapGeneratorOptions o;
  o.density_per_m2 = 5.0;  // Cannot fit 1000 pillars 0.6 m apart in 200 m^2.
  EXPECT_THROW(GenerateMap(MapKind::kForest, o, "f.pcd"), Error);
  o = MapGeneratorOptions();
  o.resolution_m = -0.1;
  EXPECT_THROW(GenerateMap(MapKind::kGate, o, "g.pcd"), Error);
  o = MapGeneratorOptions();
  o.start_m = {-30, 0, 1};
  EXPECT_THROW(GenerateMap(MapKind::kRing, o, "r.pcd"), Error);
  EXPECT_THROW(ParseMapKind("maze"), Error);
  o = MapGeneratorOptions();
  o.lane_width_m = 25.0;  // Wider than the band.
  EXPECT_THROW(GenerateMap(MapKind::kBand, o, "b.pcd"), Error);
  o = MapGeneratorOptions();
  o.route_length_m = 1e6;
  EXPECT_THROW(GenerateMap(MapKind::kBand, o, "b.pcd"), Error);
}

}  // namespace
}  // namespace eva
