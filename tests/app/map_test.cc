// Map: the map as read, its inflation and the field, against the loader that
// inflates while it loads (the Map must hold exactly what LoadMap makes).
#include "eva/app/map.h"

#include <gtest/gtest.h>

#include <thread>

#include "eva/common/error.h"
#include "eva/map/esdf.h"
#include "test_util.h"

namespace eva {
namespace {

using test::SourcePath;

const std::string kCorridor = SourcePath("datasets/fidelity/corridor.pcd");

TEST(MapTest, HoldsTheMapAsReadItsInflationAndTheInflatedField) {
  MapLoadOptions options;
  options.inflation_radius_m = 0.2;
  const Map map = Map::Load(kCorridor, options);
  MapLoadOptions raw = options;
  raw.inflation_radius_m = 0.0;
  const LoadedMap as_read = LoadMap(kCorridor, raw);
  const LoadedMap inflated = LoadMap(kCorridor, options);
  EXPECT_EQ(map.inflation_radius_m(), 0.2);
  EXPECT_EQ(map.true_grid().cells(), as_read.grid.cells());
  EXPECT_EQ(map.inflated_grid().cells(), inflated.grid.cells());
  EXPECT_NE(map.inflated_grid().cells(), map.true_grid().cells());
  EXPECT_EQ(map.field().values(), Esdf::Compute(inflated.grid).values());
  EXPECT_EQ(map.summary().occupied_before_inflation, as_read.summary.occupied_before_inflation);
  EXPECT_EQ(map.field_summary().occupied_voxels, inflated.grid.CountOccupied());
}

TEST(MapTest, CopiesShareTheFieldMadeOnceWhoeverAsksFirst) {
  const Map map = Map::Load(kCorridor);
  const Map copy = map;
  const float* a = nullptr;
  const float* b = nullptr;
  std::thread one([&] { a = map.field().values().data(); });
  std::thread two([&] { b = copy.field().values().data(); });
  one.join();
  two.join();
  EXPECT_EQ(a, b);
  EXPECT_EQ(&map.inflated_grid(), &copy.inflated_grid());
}

TEST(MapTest, AMapSourceLoadsAFileAroundThePointsAndKeepsAMapAsItIs) {
  MapSource file{kCorridor, {}, std::nullopt};
  const Eigen::Vector3d far(0.0, 30.0, 1.0);
  const Map grown = file.Resolve({far});
  EXPECT_TRUE(grown.spec().Contains(far));
  EXPECT_EQ(grown.summary().bounds_source, "data+points");
  const Map plain = Map::Load(kCorridor);
  EXPECT_FALSE(plain.spec().Contains(far));
  const MapSource given{"", {}, plain};
  const Map kept = given.Resolve({far});
  EXPECT_EQ(kept.spec().dims, plain.spec().dims);
  EXPECT_EQ(&kept.true_grid(), &plain.true_grid());
  EXPECT_FALSE(given.FindScenario());  // A Map's scenario is not a mission.
  EXPECT_THROW(MapSource{}.Resolve(), Error);
}

TEST(MapTest, AScenarioFileGivesItsScenario) {
  const MapSource source{SourcePath("datasets/fidelity/corridor.yaml"), {}, std::nullopt};
  const std::optional<Scenario> s = source.FindScenario();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->start_m, Eigen::Vector3d(-10, 0, 1));
  EXPECT_FALSE((MapSource{kCorridor, {}, std::nullopt}.FindScenario()));
}

TEST(MapTest, ABadInflationIsRefusedNamingIt) {
  MapLoadOptions options;
  options.inflation_radius_m = -1.0;
  const std::string error = test::ErrorOf([&] { Map::Load(kCorridor, options); });
  EXPECT_NE(error.find("inflation radius"), std::string::npos) << error;
}

TEST(MapTest, FirstOutsideNamesThePointAndTheBounds) {
  GridSpec spec;
  spec.origin_m = {0.0, 0.0, 0.0};
  spec.resolution_m = 0.5;
  spec.dims = {4, 2, 2};
  const std::optional<OutsidePoint> o =
      FirstOutside({{1.0, 0.5, 0.5}, {3.0, 0.5, 0.5}, {9.0, 0.0, 0.0}}, spec);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->index, 1u);
  EXPECT_EQ(o->sentence,
            "(3.00, 0.50, 0.50) lies outside [0.00, 2.00] x [0.00, 1.00] x [0.00, 1.00]");
  EXPECT_FALSE(FirstOutside({{1.0, 0.5, 0.5}}, spec));
}

}  // namespace
}  // namespace eva
