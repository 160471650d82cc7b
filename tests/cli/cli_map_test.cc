// End-to-end tests of `eva map ...` through the real binary.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "eva/map/esdf_interpolator.h"
#include "eva/map/map_loader.h"
#include "eva/map/pcd_io.h"
#include "eva/map/sparse_occupancy.h"
#include "test_util.h"

namespace eva {
namespace {

namespace fs = std::filesystem;

TEST(CliMapTest, GenInfoQueryAndSliceWorkTogether) {
  const std::string dir = test::ScratchDir("cli_map");
  auto r = test::RunEva(dir, "map gen forest --density 0.28 --seed 5 --out forest.pcd");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(dir + "/forest.pcd"));
  ASSERT_TRUE(fs::exists(dir + "/forest.yaml"));

  r = test::RunEva(dir, "map info forest.yaml --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const LoadedMap m = LoadMap(dir + "/forest.yaml");
  EXPECT_EQ(j["points"].get<int64_t>(), m.summary.points);
  EXPECT_EQ(j["skipped_points"].get<int64_t>(), 0);
  EXPECT_EQ(j["voxels"].get<int64_t>(), 600000);
  EXPECT_EQ(j["occupied_voxels"].get<int64_t>(), m.grid.CountOccupied());
  EXPECT_DOUBLE_EQ(j["resolution"].get<double>(), 0.1);
  EXPECT_EQ(j["bounds_min"][0].get<double>(), -20.0);
  EXPECT_EQ(j["bounds_max"][2].get<double>(), 3.0);
  EXPECT_GE(j["esdf_ms"].get<double>(), 0.0);
  // The load's phases, each reported, add up to it.
  const double read = j["read_ms"], voxelize = j["voxelize_ms"], inflate = j["inflate_ms"];
  EXPECT_GT(read, 0.0);
  EXPECT_GT(voxelize, 0.0);
  EXPECT_GE(inflate, 0.0);
  EXPECT_NEAR(read + voxelize + inflate, j["load_ms"].get<double>(), 1e-9);
  EXPECT_EQ(j["bounds_source"], "scenario");
  // The cloud alone: bounds around its data; --bounds: the ones given.
  for (const auto& [args, source] : std::vector<std::pair<std::string, std::string>>{
           {"forest.pcd", "data"}, {"forest.pcd --bounds -20 -3 0 20 3 3", "given"}}) {
    r = test::RunEva(dir, "map info " + args + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out)["bounds_source"], source) << args;
  }

  const Esdf esdf = Esdf::Compute(m.grid);
  const EsdfInterpolator interp(esdf);
  r = test::RunEva(dir, "map query forest.yaml -3.21 0.4 1.1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::istringstream lines(r.out);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  EXPECT_EQ(header, "x,y,z,distance,gx,gy,gz");
  double x, y, z, d, gx;
  char c;
  std::istringstream(row) >> x >> c >> y >> c >> z >> c >> d >> c >> gx;
  const DistanceSample s = interp.Evaluate({-3.21, 0.4, 1.1});
  EXPECT_NEAR(d, s.distance_m, 1e-6);
  EXPECT_NEAR(gx, s.gradient.x(), 1e-6);

  std::ofstream(dir + "/points.csv") << "x,y,z\n0,0,1\n1,1,1\n# comment\n-19,0,1\n";
  r = test::RunEva(dir, "map query forest.yaml --points points.csv --interp trilinear --hessian");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 4);
  EXPECT_NE(r.out.find("hxx"), std::string::npos);

  r = test::RunEva(dir, "map slice forest.yaml --z 1 --out slice.png");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GT(fs::file_size(dir + "/slice.png"), 1000u);
}

TEST(CliMapTest, ReadsEveryShippedMapFormat) {
  const std::string dir = test::ScratchDir("cli_formats");
  for (const std::string map : {"kr_forest_70.pcd", "kr_indoor_lab.pcd", "octomap_geb079.bt"}) {
    const auto r = test::RunEva(dir, "map info '" + test::SourcePath("maps/" + map) + "' --json");
    ASSERT_EQ(r.exit_code, 0) << map << ": " << r.err;
    EXPECT_GT(nlohmann::json::parse(r.out)["occupied_voxels"].get<int64_t>(), 1000) << map;
  }
}

TEST(CliMapTest, InfoReportsALongMapSparseWithItsBlocksAndReadSpeed) {
  const std::string dir = test::ScratchDir("cli_sparse_info");
  auto r = test::RunEva(dir, "map gen band --length 1000 --heading 30 --seed 2 --out band.pcd");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  r = test::RunEva(dir, "map info band.pcd --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  PcdReadSummary pcd;
  const std::vector<Eigen::Vector3d> points = ReadPcdPoints(dir + "/band.pcd", &pcd);
  EXPECT_EQ(j["storage"], "sparse");
  EXPECT_GT(j["voxels"].get<int64_t>(), int64_t{1'000'000'000});  // The box's.
  // Blocks where the points are: at least one per 1.6 m of band, at most a
  // few per point (the pillars' points, inflated by a voxel).
  EXPECT_GT(j["blocks"].get<int64_t>(), 1000 / 1.6);
  EXPECT_LT(j["blocks"].get<int64_t>(), 8 * static_cast<int64_t>(points.size()));
  EXPECT_DOUBLE_EQ(j["map_bytes"].get<double>(),
                   SparseOccupancy::BlockBytes(j["blocks"].get<int64_t>()));
  EXPECT_DOUBLE_EQ(j["file_bytes"].get<double>(),
                   static_cast<double>(fs::file_size(dir + "/band.pcd")));
  EXPECT_GT(j["read_mb_per_s"].get<double>(), 0.0);
  EXPECT_TRUE(j["min_distance"].is_null());
  EXPECT_EQ(j["occupied_before_inflation"].get<int64_t>(), static_cast<int64_t>(points.size()));
  EXPECT_GT(j["occupied_voxels"].get<int64_t>(), j["occupied_before_inflation"].get<int64_t>());
  r = test::RunEva(dir, "map info band.pcd");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("storage          sparse, "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" MB/s)"), std::string::npos) << r.out;
}

struct BadCase {
  std::string name;
  std::string args;
  std::string message;  // Must appear in stderr.
};

TEST(CliMapTest, BadInputExitsTwoWithAClearMessageAndNoOutput) {
  const std::string dir = test::ScratchDir("cli_bad");
  std::ofstream(dir + "/map.xyz") << "1 2 3\n";
  std::ofstream(dir + "/empty.pcd").close();
  std::ofstream(dir + "/garbage.bt") << "not an octree\n";
  std::ofstream(dir + "/nan.pcd")
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\nnan 0 0\n0 nan 0\n";
  std::ofstream(dir + "/utm.pcd")
      << "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
         "WIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n0 0 0\n450000 5300000 10\n";
  std::ofstream(dir + "/bad_points.csv") << "0,0,1\n1,one,1\n";
  ASSERT_EQ(test::RunEva(dir, "map gen gate --out ok.pcd").exit_code, 0);
  fs::copy_file(dir + "/ok.pcd", dir + "/cut.pcd");
  fs::resize_file(dir + "/cut.pcd", fs::file_size(dir + "/ok.pcd") / 2);
  const std::vector<BadCase> cases = {
      {"missing file", "map info absent.pcd", "absent.pcd: no such file"},
      {"unknown extension", "map info map.xyz", "unknown map format"},
      {"empty pcd", "map info empty.pcd", "empty.pcd: empty file"},
      {"truncated pcd", "map info cut.pcd", "cut.pcd"},
      {"corrupt octomap", "map info garbage.bt", "garbage.bt: not an OctoMap"},
      {"only NaN points", "map info nan.pcd", "nan.pcd: the map holds no obstacle"},
      {"zero resolution", "map info ok.pcd --resolution 0", "resolution"},
      {"negative resolution", "map info ok.pcd --resolution -0.1", "resolution"},
      {"flat bounds", "map info ok.pcd --bounds 0 0 0 1 1 0", "bounds"},
      {"over the budget", "map info ok.pcd --bounds -1e4 -1e4 0 1e4 1e4 10 --max-memory-gb 1e-6",
       "blocks of 16^3 voxels"},
      {"beyond 1e6 m", "map info utm.pcd", "utm.pcd: the map's obstacles reach"},
      {"bad interp", "map query ok.pcd 0 0 1 --interp cubic", "unknown interpolation"},
      {"bad points line", "map query ok.pcd --points bad_points.csv", "bad_points.csv:2: 'one'"},
      {"slice outside", "map slice ok.yaml --z 7 --out s.png", "outside the map"},
      {"slice into no folder", "map slice ok.yaml --z 1 --out nofolder/s.png", "does not exist"},
      {"gen bad kind", "map gen maze --out m.pcd", "unknown map kind"},
      {"gen too dense", "map gen forest --density 9 --out d.pcd", "could place only"},
      {"gen not pcd", "map gen forest --out forest.txt", "must be a .pcd"},
      {"unknown command", "map frobnicate", ""},
      {"missing argument", "map info", ""},
  };
  for (const BadCase& c : cases) {
    const size_t files_before =
        std::distance(fs::directory_iterator(dir), fs::directory_iterator());
    const auto r = test::RunEva(dir, c.args);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.name << ": " << r.err;
    const size_t files_after = std::distance(fs::directory_iterator(dir), fs::directory_iterator());
    EXPECT_EQ(files_after, files_before) << c.name << " left a file behind";
  }
}

TEST(CliMapTest, ExistingOutputIsKeptUnlessForced) {
  const std::string dir = test::ScratchDir("cli_force");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --seed 1 --out f.pcd").exit_code, 0);
  const std::string original = test::Slurp(dir + "/f.pcd");
  std::ofstream(dir + "/s.png") << "precious";
  auto r = test::RunEva(dir, "map gen forest --seed 2 --out f.pcd");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("already exists"), std::string::npos) << r.err;
  EXPECT_EQ(test::Slurp(dir + "/f.pcd"), original);
  r = test::RunEva(dir, "map slice f.yaml --z 1 --out s.png");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::Slurp(dir + "/s.png"), "precious");
  ASSERT_EQ(test::RunEva(dir, "map gen forest --seed 2 --out f.pcd --force").exit_code, 0);
  EXPECT_NE(test::Slurp(dir + "/f.pcd"), original);
  ASSERT_EQ(test::RunEva(dir, "map slice f.yaml --z 1 --out s.png --force").exit_code, 0);
  EXPECT_NE(test::Slurp(dir + "/s.png"), "precious");
}

}  // namespace
}  // namespace eva
