#include "eva/path/guide_path.h"

#include <gtest/gtest.h>

#include <random>

#include "eva/common/error.h"
#include "random_grid.h"
#include "test_util.h"

namespace eva {
namespace {

// An empty 6 x 4 x 1 m box and a wall with a door, as in the A* tests.
Esdf DoorMap() {
  const GridSpec spec = GridSpec::FromBounds({0, 0, 0}, {6, 4, 1}, 0.1);
  OccupancyGrid grid(spec);
  for (int k = 0; k < spec.dims.z(); ++k)
    for (int j = 0; j < 25; ++j)
      for (int i = 29; i <= 30; ++i) grid.SetOccupied({i, j, k});
  return Esdf::Compute(grid);
}

TEST(GuidePathTest, UniformSpacingExactEndsNoDuplicatesAndTraversable) {
  const Esdf esdf = DoorMap();
  AStarOptions astar;
  const Eigen::Vector3d start(0.52, 0.61, 0.47), goal(5.43, 0.77, 0.52);
  std::vector<Eigen::Vector3i> cells;
  ASSERT_TRUE(FindPath(esdf, start, goal, astar, &cells).ok());
  GuidePathOptions options;
  options.spacing_m = 0.1;
  const GuidePath guide = MakeGuidePath(esdf, cells, start, goal, astar, options);
  ASSERT_GE(guide.points.size(), 3u);
  EXPECT_EQ(guide.points.front(), start);
  EXPECT_EQ(guide.points.back(), goal);
  EXPECT_LT(guide.vertices.size(), cells.size() / 4);  // Shortened.
  // Equal arc-length spacing, at most the requested one.
  const double expected = guide.length_m / (guide.points.size() - 1);
  EXPECT_LE(expected, 0.1 + 1e-12);
  EXPECT_GT(expected, 0.09);
  double along = 0.0;
  for (size_t i = 1; i < guide.points.size(); ++i) {
    const double step = (guide.points[i] - guide.points[i - 1]).norm();
    EXPECT_GT(step, 1e-6);             // No duplicates.
    EXPECT_LE(step, expected + 1e-9);  // Chords never exceed the arc.
    along += step;
  }
  EXPECT_NEAR(along, guide.length_m, 0.05);  // Only corners are cut.
  for (size_t i = 1; i < guide.vertices.size(); ++i) {
    EXPECT_TRUE(SegmentIsTraversable(esdf, guide.vertices[i - 1], guide.vertices[i], astar));
  }
  // The polyline is no longer than the voxel path and at least the straight line.
  EXPECT_LE(guide.length_m, FindPath(esdf, start, goal, astar, &cells).path_length_m + 0.2);
  EXPECT_GE(guide.length_m, (goal - start).norm());
}

TEST(GuidePathTest, SegmentTraversalAgreesWithDenseSampling) {
  // Reference: samples every hundredth of a voxel; a segment is traversable
  // iff all of them lie in traversable voxels (up to grazing corners, skipped
  // by requiring agreement of the reference at two sampling densities).
  const OccupancyGrid grid = test::RandomGrid({20, 20, 8}, 0.1, 0.02, 9);
  const Esdf esdf = Esdf::Compute(grid);
  AStarOptions astar;
  astar.clearance_m = 0.0;
  const auto sampled = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, int per_voxel) {
    const int n = std::max(1, static_cast<int>((b - a).norm() / 0.1 * per_voxel));
    for (int k = 0; k <= n; ++k) {
      if (!IsTraversable(esdf, esdf.spec().VoxelOf(a + (b - a) * (double(k) / n)), astar))
        return false;
    }
    return true;
  };
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> ux(-0.95, 0.95), uy(2.05, 3.95), uz(0.55, 1.25);
  int checked = 0, free_segments = 0;
  for (int t = 0; t < 2000; ++t) {
    const Eigen::Vector3d a(ux(rng), uy(rng), uz(rng)), b(ux(rng), uy(rng), uz(rng));
    const bool coarse = sampled(a, b, 100), fine = sampled(a, b, 400);
    if (coarse != fine) continue;
    ++checked;
    free_segments += fine;
    ASSERT_EQ(SegmentIsTraversable(esdf, a, b, astar), fine)
        << a.transpose() << " -> " << b.transpose();
  }
  EXPECT_GT(checked, 1900);
  EXPECT_GT(free_segments, 100);
  EXPECT_LT(free_segments, checked - 100);
}

TEST(GuidePathTest, StraightLineInFreeSpaceIsOneSegment) {
  const Esdf esdf = DoorMap();
  AStarOptions astar;
  std::vector<Eigen::Vector3i> cells;
  const Eigen::Vector3d start(0.5, 3.5, 0.5), goal(5.5, 3.5, 0.5);
  ASSERT_TRUE(FindPath(esdf, start, goal, astar, &cells).ok());
  const GuidePath guide = MakeGuidePath(esdf, cells, start, goal, astar, GuidePathOptions());
  EXPECT_EQ(guide.vertices.size(), 2u);
  EXPECT_NEAR(guide.length_m, 5.0, 1e-12);
  EXPECT_EQ(guide.points.size(), 51u);
  EXPECT_NEAR(guide.points[10].x(), 1.5, 1e-12);
}

// The released code's guide points: every vertex after the start twice.
TEST(GuidePathTest, TheReleasedCodesGuideRepeatsEveryVertex) {
  const Esdf esdf = DoorMap();
  AStarOptions astar;
  std::vector<Eigen::Vector3i> cells;
  const Eigen::Vector3d start(0.5, 3.5, 0.5), goal(5.5, 3.5, 0.5);
  ASSERT_TRUE(FindPath(esdf, start, goal, astar, &cells).ok());
  GuidePathOptions options;
  options.repeat_vertices = true;
  const GuidePath guide = MakeGuidePath(esdf, cells, start, goal, astar, options);
  ASSERT_EQ(guide.points.size(), 52u);  // 51 and the goal again.
  EXPECT_EQ(guide.points[50], goal);
  EXPECT_EQ(guide.points[51], goal);
  EXPECT_NEAR(guide.points[10].x(), 1.5, 1e-12);
}

TEST(GuidePathTest, StartEqualToGoalGivesOnePointAndBadSpacingIsRefused) {
  const Esdf esdf = DoorMap();
  AStarOptions astar;
  std::vector<Eigen::Vector3i> cells;
  const Eigen::Vector3d p(1.0, 1.0, 0.5);
  ASSERT_TRUE(FindPath(esdf, p, p, astar, &cells).ok());
  EXPECT_EQ(MakeGuidePath(esdf, cells, p, p, astar, GuidePathOptions()).points.size(), 1u);
  GuidePathOptions bad;
  bad.spacing_m = 0.0;
  EXPECT_THROW(MakeGuidePath(esdf, cells, p, p, astar, bad), Error);
}

}  // namespace
}  // namespace eva
