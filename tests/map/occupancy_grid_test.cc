#include "eva/map/occupancy_grid.h"

#include <gtest/gtest.h>

#include "random_grid.h"
#include "test_util.h"

namespace eva {
namespace {

// Against brute force, on a sparse grid (Inflate stamps balls) and a dense
// one (it takes the distance transform at the larger radii).
TEST(OccupancyGridTest, InflateMarksExactlyTheVoxelsWithinTheRadius) {
  for (double density : {0.01, 0.3}) {
    const OccupancyGrid original = test::RandomGrid({18, 15, 12}, 0.1, density, 21);
    for (double radius : {0.05, 0.1, 0.17, 0.25, 0.4}) {
      OccupancyGrid grid = original;
      const int64_t added = grid.Inflate(radius);
      const GridSpec& s = grid.spec();
      int64_t expected_added = 0;
      for (int64_t i = 0; i < s.NumVoxels(); ++i) {
        const Eigen::Vector3i v = s.VoxelOfIndex(i);
        bool near = original.IsOccupied(i);
        for (int64_t j = 0; j < s.NumVoxels() && !near; ++j) {
          if (original.IsOccupied(j) &&
              (s.Centre(s.VoxelOfIndex(j)) - s.Centre(v)).norm() <= radius + 1e-9) {
            near = true;
          }
        }
        ASSERT_EQ(grid.IsOccupied(i), near) << "radius " << radius << " voxel " << v.transpose();
        if (near && !original.IsOccupied(i)) ++expected_added;
      }
      EXPECT_EQ(added, expected_added) << "density " << density << " radius " << radius;
    }
  }
}

TEST(OccupancyGridTest, FillEnclosedSpaceFillsTheInsideOfAClosedShellOnly) {
  GridSpec spec = GridSpec::FromBounds({0, 0, 0}, {1.2, 1.2, 1.2}, 0.1);
  OccupancyGrid grid(spec);
  // A closed cubic shell over voxels 2..9 and an open one (missing a face) over 0..0.
  for (int k = 2; k <= 9; ++k)
    for (int j = 2; j <= 9; ++j)
      for (int i = 2; i <= 9; ++i)
        if (i == 2 || i == 9 || j == 2 || j == 9 || k == 2 || k == 9) grid.SetOccupied({i, j, k});
  EXPECT_EQ(grid.FillEnclosedSpace(), 6 * 6 * 6);
  EXPECT_EQ(grid.CountOccupied(), 8 * 8 * 8);
  grid.SetOccupied({9, 5, 5}, false);  // A hole: nothing more is enclosed.
  for (int k = 3; k <= 8; ++k)
    for (int j = 3; j <= 8; ++j)
      for (int i = 3; i <= 8; ++i) grid.SetOccupied({i, j, k}, false);
  EXPECT_EQ(grid.FillEnclosedSpace(), 0);
}

}  // namespace
}  // namespace eva
