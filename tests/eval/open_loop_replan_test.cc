// Open-loop replanning of a logged flight (open_loop_replan.h) on a map held
// whole and on one read through a moving window: the same results where the
// window covers the map, close ones along a long band.
#include "eva/eval/open_loop_replan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "band_world.h"
#include "eva/map/map_generators.h"

namespace eva {
namespace {

struct World {
  OccupancyGrid grid;
  Eigen::Vector3d start, goal;
};

World Generated(MapKind kind, const MapGeneratorOptions& o) {
  const GeneratedMap map = GenerateMap(kind, o, "map.pcd");
  return {GeneratedMapGrid(map, 0.0), map.scenario.start_m, map.scenario.goal_m};
}

void ExpectSameSamples(const std::vector<OpenLoopSample>& a, const std::vector<OpenLoopSample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].ok, b[i].ok) << i;
    EXPECT_EQ(a[i].position_rms_m, b[i].position_rms_m) << i;
    EXPECT_EQ(a[i].speed_error_mps, b[i].speed_error_mps) << i;
    EXPECT_EQ(a[i].planned_min_clearance_m, b[i].planned_min_clearance_m) << i;
    EXPECT_EQ(a[i].logged_min_clearance_m, b[i].logged_min_clearance_m) << i;
    ASSERT_EQ(a[i].horizon.size(), b[i].horizon.size()) << i;
    for (size_t k = 0; k < a[i].horizon.size(); ++k) {
      ASSERT_EQ(a[i].horizon[k].position_m, b[i].horizon[k].position_m) << i << " " << k;
    }
  }
}

TEST(OpenLoopReplanTest, AWindowCoveringTheMapReplansAsTheWholeMap) {
  MapGeneratorOptions g;
  g.density_per_m2 = 0.28;
  g.seed = 3;
  const World w = Generated(MapKind::kForest, g);
  FlightOptions flight;
  flight.sensing.mode = SensingMode::kRange;
  const FlightLog log = Fly(w.grid, w.start, w.goal, flight);
  ASSERT_EQ(log.summary.outcome, FlightOutcome::kGoal);
  for (const bool along_route : {false, true}) {
    OpenLoopOptions whole;
    whole.every = 40;
    whole.along_route = along_route;
    OpenLoopOptions windowed = whole;
    windowed.planner.max_dense_voxels = 0;
    windowed.planner.window_m = 64.0;
    windowed.planner.window_height_m = 8.0;
    const std::vector<OpenLoopSample> a = ReplanOpenLoop(w.grid, log.flown, whole);
    const std::vector<OpenLoopSample> b = ReplanOpenLoop(w.grid, log.flown, windowed);
    EXPECT_GT(a.size(), 10u);
    ExpectSameSamples(a, b);
  }
}

TEST(OpenLoopReplanTest, ALongLogIsReplannedInAWindowThatFollowsIt) {
  // 150 m of band: 25M voxels, a windowed flight and replan by default.
  const World w = Generated(MapKind::kBand, test::Band(150.0, 25.0, 8.0, 0.15, 4, 3.0));
  ASSERT_GT(w.grid.spec().NumVoxels(), FlightOptions().max_dense_voxels);
  const auto sparse = std::make_shared<const SparseOccupancy>(SparseOccupancy::FromGrid(w.grid));
  FlightOptions flight;
  const FlightLog log = Fly(sparse, FlightMission::ToGoal(w.start, w.goal), flight);
  ASSERT_EQ(log.summary.outcome, FlightOutcome::kGoal) << log.summary.message;
  ASSERT_GT(log.summary.window_shifts, 20);
  for (const bool along_route : {false, true}) {
    OpenLoopOptions windowed;
    windowed.every = 25;
    windowed.along_route = along_route;
    OpenLoopOptions whole = windowed;
    whole.planner.max_dense_voxels = std::numeric_limits<int>::max();
    const std::vector<OpenLoopSample> a = ReplanOpenLoop(sparse, log.flown, windowed);
    const std::vector<OpenLoopSample> b = ReplanOpenLoop(sparse, log.flown, whole);
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 150u);
    double rms_a = 0.0, rms_b = 0.0;
    int clearances = 0;
    for (size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(a[i].ok) << i << ": " << a[i].message;
      ASSERT_TRUE(b[i].ok) << i << ": " << b[i].message;
      rms_a += a[i].position_rms_m / a.size();
      rms_b += b[i].position_rms_m / b.size();
      // The true clearance of the log is the whole map's below the radius.
      if (b[i].logged_min_clearance_m < 1.5) {
        EXPECT_NEAR(a[i].logged_min_clearance_m, b[i].logged_min_clearance_m, 1e-5) << i;
        ++clearances;
      }
    }
    EXPECT_GT(clearances, 10);
    EXPECT_NEAR(rms_a, rms_b, 0.02) << "along the route: " << along_route;
  }
}

}  // namespace
}  // namespace eva
