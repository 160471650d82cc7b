// The window flights and replans read of a sparse world (map_window.h):
// when it moves, the true field it holds against the field computed afresh,
// and the clearance along a trajectory against the whole map's field.
#include "eva/sim/map_window.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "band_world.h"
#include "eva/map/esdf_interpolator.h"
#include "eva/map/map_generators.h"
#include "window_interior.h"

namespace eva {
namespace {

struct BandWorld {
  OccupancyGrid grid;
  std::shared_ptr<const SparseOccupancy> sparse;
  Eigen::Vector3d start, goal;
};

BandWorld Band(double length_m, uint32_t seed) {
  const GeneratedMap map =
      GenerateMap(MapKind::kBand, test::Band(length_m, 25.0, 8.0, 0.25, seed, 2.0), "band.pcd");
  BandWorld w{GeneratedMapGrid(map, 0.0), nullptr, map.scenario.start_m, map.scenario.goal_m};
  w.sparse = std::make_shared<const SparseOccupancy>(SparseOccupancy::FromGrid(w.grid));
  return w;
}

FlightOptions Windowed(double window_m) {
  FlightOptions o;
  o.max_dense_voxels = 0;
  o.window_m = window_m;
  o.window_height_m = 4.0;
  o.window_shift_m = 2.0;
  return o;
}

TEST(TrueFieldWindowTest, TheWholeMapsIsExactAMovedOnesTheWorldsClampedToTheRadius) {
  const BandWorld w = Band(40.0, 1);
  const GridSpec& spec = w.grid.spec();
  const Esdf truth = Esdf::Compute(w.grid);
  const TrueFieldWindow whole(w.sparse, spec, 1.0);
  EXPECT_FALSE(whole.windowed());
  EXPECT_EQ(whole.field().values(), truth.values());

  const double radius = 1.0;
  const int pad = 11;  // Voxels: the radius and one.
  GridSpec window = spec;
  window.dims = {120, 90, spec.dims.z()};
  TrueFieldWindow moving(w.sparse, window, radius);
  ASSERT_TRUE(moving.windowed());
  Eigen::Vector3i at = Eigen::Vector3i::Zero();
  const Eigen::Vector3i room(spec.dims.x() - window.dims.x(), spec.dims.y() - window.dims.y(), 0);
  int64_t checked = 0;
  for (const Eigen::Vector3i& step :
       {Eigen::Vector3i(17, 9, 0), Eigen::Vector3i(40, 3, 0), Eigen::Vector3i(-12, 11, 0),
        Eigen::Vector3i(40, 40, 0), Eigen::Vector3i(85, 30, 0), Eigen::Vector3i(40, 0, 0)}) {
    const Eigen::Vector3i offset = (at + step).cwiseMax(0).cwiseMin(room) - at;
    moving.Shift(offset);
    at += offset;
    ASSERT_EQ(w.sparse->OffsetOf(moving.spec()), at);
    for (int k = 0; k < window.dims.z(); ++k)
      for (int j = 0; j < window.dims.y(); ++j)
        for (int i = 0; i < window.dims.x(); ++i) {
          const Eigen::Vector3i v(i, j, k);
          const float got = moving.field().At(v);
          ASSERT_LE(std::abs(got), radius);
          if (!test::InWindowInterior(v, at, window.dims, spec.dims, pad)) continue;
          const float expected =
              std::clamp(truth.At(v + at), static_cast<float>(-radius), static_cast<float>(radius));
          ASSERT_NEAR(got, expected, 1e-5)
              << "at " << v.transpose() << " window at " << at.transpose();
          ++checked;
        }
  }
  EXPECT_GT(checked, 100000);
}

TEST(WindowFollowOffsetTest, MovesEveryShiftAndAtOnceToTheMapsBorder) {
  const BandWorld w = Band(60.0, 2);
  const FlightOptions o = Windowed(10.0);  // 100 voxels, moved every 2 m.
  const GridSpec& map = w.sparse->spec();
  const GridSpec window = FlightWindow(map, w.start + Eigen::Vector3d(20, 8, 0), o);
  ASSERT_EQ(window.dims.x(), 100);
  const Eigen::Vector3d centre = window.Centre(window.dims / 2);
  EXPECT_EQ(WindowFollowOffset(*w.sparse, window, centre + Eigen::Vector3d(1.9, 0, 0), o),
            Eigen::Vector3i::Zero());
  EXPECT_EQ(WindowFollowOffset(*w.sparse, window, centre + Eigen::Vector3d(2.0, 0, 0), o),
            Eigen::Vector3i(20, 0, 0));
  // Near the map's first corner the window goes to it whatever the distance.
  const GridSpec corner = FlightWindow(map, map.origin_m + Eigen::Vector3d(5.5, 5.5, 1), o);
  const Eigen::Vector3i to_corner =
      WindowFollowOffset(*w.sparse, corner, map.origin_m + Eigen::Vector3d(4.9, 5.5, 1), o);
  EXPECT_EQ(to_corner, Eigen::Vector3i(-w.sparse->OffsetOf(corner).x(), 0, 0));
}

TEST(WindowMetricsTest, TheClearanceAlongATrajectoryIsTheWholeMapsBelowTheRadius) {
  const BandWorld w = Band(60.0, 3);
  // Along the band's centre, then a zig-zag between the pillars.
  Trajectory path;
  const Eigen::Vector3d along = (w.goal - w.start).normalized();
  const Eigen::Vector3d across(-along.y(), along.x(), 0.0);
  for (int i = 0; i <= 600; ++i) {
    TrajectorySample s;
    s.t_s = 0.1 * i;
    s.position_m = w.start + 0.1 * i * along + 3.0 * std::sin(0.05 * i) * across;
    path.samples.push_back(s);
  }
  const Esdf whole = Esdf::Compute(w.grid);
  const EsdfInterpolator field(whole);
  const TrajectoryMetrics expected = ComputeTrajectoryMetrics(path, &field);
  FlightOptions o = Windowed(12.0);
  o.sensing.esdf_update_radius_m = 2.0;
  ASSERT_LT(expected.min_clearance_m, 1.5);  // Passes pillars closer than the radius.
  const TrajectoryMetrics windowed = ComputeTrajectoryMetrics(path, w.sparse, o);
  EXPECT_NEAR(windowed.min_clearance_m, expected.min_clearance_m, 1e-6);
  EXPECT_EQ(windowed.path_length_m, expected.path_length_m);
  // A window covering the map: the whole map's field, wherever the path goes.
  o.window_m = 100.0;
  o.window_height_m = 10.0;
  EXPECT_EQ(ComputeTrajectoryMetrics(path, w.sparse, o).min_clearance_m, expected.min_clearance_m);
}

}  // namespace
}  // namespace eva
