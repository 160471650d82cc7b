#include "eva/map/map_loader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "eva/common/error.h"
#include "eva/map/pcd_io.h"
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
  MapLoadOptions huge;
  huge.bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(1e4, 1e4, 100));
  const std::string budget = ExpectError(pcd, huge);
  EXPECT_NE(budget.find("memory budget"), std::string::npos) << budget;
  EXPECT_NE(budget.find(pcd), std::string::npos) << budget;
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
