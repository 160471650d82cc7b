#include "eva/map/map_loader.h"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <random>

#include "eva/common/error.h"
#include "eva/map/pcd_io.h"
#include "eva/map/sparse_occupancy.h"
#include "test_util.h"

namespace eva {
namespace {

std::string ExpectError(const std::string& path, const MapLoadOptions& o = {}) {
  try {
    LoadMap(path, o);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an error for " << path;
  return "";
}

TEST(MapLoaderTest, GivenBoundsDropAndCountPointsOutside) {
  const std::string path = test::ScratchDir("loader_bounds") + "/p.pcd";
  WritePcdPoints(path, {{0.05, 0.05, 0.05}, {0.95, 0.95, 0.95}, {1.5, 0.5, 0.5}, {-0.2, 0, 0}},
                 false);
  MapLoadOptions o;
  o.bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  o.inflation_radius_m = 0.0;
  const LoadedMap m = LoadMap(path, o);
  EXPECT_EQ(m.summary.points, 4);
  EXPECT_EQ(m.summary.outside_bounds, 2);
  EXPECT_EQ(m.grid.spec().dims, Eigen::Vector3i(10, 10, 10));
  EXPECT_EQ(m.grid.CountOccupied(), 2);
  EXPECT_TRUE(m.grid.IsOccupied(Eigen::Vector3i(9, 9, 9)));
}

TEST(MapLoaderTest, InflationDefaultsToOneTenthOfAMetre) {
  const std::string path = test::ScratchDir("loader_inflate") + "/p.pcd";
  WritePcdPoints(path, {{0.55, 0.55, 0.55}}, false);
  MapLoadOptions o;
  o.bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  const LoadedMap m = LoadMap(path, o);
  EXPECT_EQ(m.summary.occupied_before_inflation, 1);
  EXPECT_EQ(m.grid.CountOccupied(), 7);  // The voxel and its six face neighbours.
}

TEST(MapLoaderTest, ReadsTheShippedForestAt10Centimetres) {
  const LoadedMap m = LoadMap(test::SourcePath("maps/kr_forest_70.pcd"));
  EXPECT_EQ(m.summary.format, "pcd");
  EXPECT_EQ(m.summary.points, 107383);
  EXPECT_DOUBLE_EQ(m.grid.spec().resolution_m, 0.1);
  EXPECT_GT(m.grid.CountOccupied(), m.summary.occupied_before_inflation);
}

TEST(MapLoaderTest, BadInputNamesTheFileAndTheProblem) {
  const std::string dir = test::ScratchDir("loader_bad");
  std::ofstream(dir + "/map.xyz") << "1 2 3\n";
  EXPECT_NE(ExpectError(dir + "/map.xyz").find("unknown map format"), std::string::npos);
  EXPECT_NE(ExpectError(dir + "/absent.pcd").find("no such file"), std::string::npos);
  const std::string pcd = dir + "/p.pcd";
  WritePcdPoints(pcd, {{0, 0, 0}, {1, 1, 1}}, false);
  MapLoadOptions o;
  o.resolution_m = 0.0;
  EXPECT_NE(ExpectError(pcd, o).find("resolution"), std::string::npos);
  o.resolution_m = -1.0;
  EXPECT_NE(ExpectError(pcd, o).find("resolution"), std::string::npos);
  MapLoadOptions far;
  far.bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Constant(5), Eigen::Vector3d::Constant(6));
  EXPECT_NE(ExpectError(pcd, far).find("no obstacle inside the bounds"), std::string::npos);
  MapLoadOptions flat;
  flat.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 0));
  EXPECT_NE(ExpectError(pcd, flat).find("bounds"), std::string::npos);
  // A box too big for a dense grid is held sparse unless told otherwise...
  MapLoadOptions huge;
  huge.bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(1e4, 1e4, 100));
  huge.max_dense_voxels = std::numeric_limits<int64_t>::max();
  const std::string budget = ExpectError(pcd, huge);
  EXPECT_NE(budget.find("memory budget"), std::string::npos) << budget;
  EXPECT_NE(budget.find(pcd), std::string::npos) << budget;
  // ...and a sparse map is refused as soon as its blocks pass the budget.
  const std::string apart = dir + "/apart.pcd";
  WritePcdPoints(apart, {{1, 1, 1}, {6, 6, 6}}, false);
  MapLoadOptions tight;
  tight.bounds = huge.bounds;
  tight.memory_budget_bytes = 1.5 * SparseOccupancy::BlockBytes(1);
  const std::string blocks = ExpectError(apart, tight);
  EXPECT_NE(blocks.find("at least 2 blocks of 16^3 voxels"), std::string::npos) << blocks;
  EXPECT_NE(blocks.find("--max-memory-gb"), std::string::npos) << blocks;
  tight.memory_budget_bytes = 2.5 * SparseOccupancy::BlockBytes(1);
  tight.inflation_radius_m = 0.0;
  EXPECT_EQ(LoadMap(apart, tight).summary.blocks, 2);
  // Inflated, the voxels could reach the 7 blocks around each: refused.
  tight.inflation_radius_m = 0.1;
  const std::string inflation = ExpectError(apart, tight);
  EXPECT_NE(inflation.find("its inflation by 0.1 m could need more than 2 blocks"),
            std::string::npos)
      << inflation;
  // Coordinates beyond +-1e6 m: a sentence, not a clamp.
  const std::string utm = dir + "/utm.pcd";
  WritePcdPoints(utm, {{0, 0, 0}, {4.5e5, 5.3e6, 10}}, false);
  const std::string beyond = ExpectError(utm);
  EXPECT_NE(beyond.find("utm.pcd: the map's obstacles reach (450000, 5300000, 10), beyond +-1e6 m"),
            std::string::npos)
      << beyond;
}

TEST(MapLoaderTest, AMapOfManyVoxelsIsHeldSparseWithTheVoxelsItWouldHaveDense) {
  const std::string dir = test::ScratchDir("loader_sparse");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> x(0, 6), y(-1, 3), z(0, 2);
  std::vector<Eigen::Vector3d> points;
  for (int n = 0; n < 3000; ++n) points.emplace_back(x(rng), y(rng), z(rng));
  WritePcdPoints(dir + "/small.pcd", points, false);
  // Forced sparse, against the dense load: the same grid, the same voxels
  // after inflation.
  MapLoadOptions o;
  o.inflation_radius_m = 0.25;
  const LoadedMap dense = LoadMap(dir + "/small.pcd", o);
  o.max_dense_voxels = 1000;
  const LoadedMap sparse = LoadMap(dir + "/small.pcd", o);
  ASSERT_EQ(dense.summary.storage, "dense");
  ASSERT_TRUE(sparse.sparse.has_value());
  EXPECT_EQ(sparse.summary.storage, "sparse");
  ASSERT_TRUE(sparse.spec() == dense.grid.spec());
  EXPECT_EQ(sparse.summary.occupied_before_inflation, dense.summary.occupied_before_inflation);
  OccupancyGrid back(sparse.spec());
  sparse.sparse->CopyInto(&back);
  EXPECT_EQ(back.cells(), dense.grid.cells());
  EXPECT_EQ(sparse.summary.blocks, sparse.sparse->blocks());
  EXPECT_DOUBLE_EQ(sparse.summary.map_bytes, sparse.sparse->bytes());
  EXPECT_DOUBLE_EQ(dense.summary.map_bytes, static_cast<double>(dense.grid.spec().NumVoxels()));
  // The default threshold: a 400 m x 300 m map is sparse, its blocks follow
  // the points (a diagonal line of them), not its box of 720M voxels.
  std::vector<Eigen::Vector3d> line;
  for (int n = 0; n < 2000; ++n) line.emplace_back(0.2 * n, 0.15 * n, 0.003 * n);
  WritePcdPoints(dir + "/line.pcd", line, false);
  const LoadedMap big = LoadMap(dir + "/line.pcd");
  ASSERT_TRUE(big.sparse.has_value());
  EXPECT_GT(big.spec().NumVoxels(), 700'000'000);
  EXPECT_EQ(big.summary.occupied_before_inflation, 2000);
  EXPECT_LE(big.summary.blocks, 2000 * 2);  // Inflated by a voxel: a few blocks a point at most.
  EXPECT_LT(big.summary.map_bytes, 2e6);
  EXPECT_GT(big.summary.file_bytes, 2000 * 12);
}

TEST(MapLoaderTest, ScenarioSuppliesMapBoundsAndResolution) {
  const std::string dir = test::ScratchDir("loader_scenario");
  WritePcdPoints(dir + "/m.pcd", {{0.3, 0.3, 0.3}}, false);
  std::ofstream(dir + "/s.yaml")
      << "map: m.pcd\nbounds: {min: [0, 0, 0], max: [2, 1, 1]}\n"
         "resolution: 0.25\nstart: [0.1, 0.1, 0.1]\ngoal: [1.9, 0.9, 0.9]\n";
  const LoadedMap m = LoadMap(dir + "/s.yaml");
  ASSERT_TRUE(m.scenario.has_value());
  EXPECT_EQ(m.grid.spec().dims, Eigen::Vector3i(8, 4, 4));
  EXPECT_EQ(m.summary.path, dir + "/m.pcd");
  MapLoadOptions fine;
  fine.resolution_m = 0.1;  // An explicit option wins over the scenario.
  EXPECT_EQ(LoadMap(dir + "/s.yaml", fine).grid.spec().dims, Eigen::Vector3i(20, 10, 10));
}

}  // namespace
}  // namespace eva
