#include "eva/map/map_generators.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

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
}

}  // namespace
}  // namespace eva
