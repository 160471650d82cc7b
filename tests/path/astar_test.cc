#include "eva/path/astar.h"

#include <gtest/gtest.h>

#include <queue>

#include "random_grid.h"
#include "test_util.h"

namespace eva {
namespace {

// Dijkstra over the same graph (26-connected voxels, Euclidean edge costs,
// the same traversability), as the brute-force reference.
double DijkstraLength(const Esdf& esdf, const Eigen::Vector3i& start, const Eigen::Vector3i& goal,
                      const AStarOptions& options) {
  const GridSpec& spec = esdf.spec();
  std::vector<double> dist(spec.NumVoxels(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int64_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  dist[spec.Index(start)] = 0.0;
  queue.push({0.0, spec.Index(start)});
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > dist[i]) continue;
    const Eigen::Vector3i v = spec.VoxelOfIndex(i);
    if (v == goal) return d * spec.resolution_m;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i w = v + Eigen::Vector3i(dx, dy, dz);
          if (w == v || !IsTraversable(esdf, w, options)) continue;
          const double nd = d + Eigen::Vector3d(dx, dy, dz).norm();
          if (nd < dist[spec.Index(w)]) {
            dist[spec.Index(w)] = nd;
            queue.push({nd, spec.Index(w)});
          }
        }
  }
  return std::numeric_limits<double>::infinity();
}

TEST(AStarTest, PathLengthEqualsDijkstraOnRandomGrids) {
  AStarOptions options;
  options.clearance_m = 0.0;  // Only occupied voxels are blocked.
  int compared = 0;
  for (uint32_t seed = 1; seed <= 30; ++seed) {
    const OccupancyGrid grid = test::RandomGrid({14, 11, 6}, 0.1, 0.25, seed);
    const Esdf esdf = Esdf::Compute(grid);
    std::mt19937 rng(seed);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::Vector3i s(rng() % 14, rng() % 11, rng() % 6),
          g(rng() % 14, rng() % 11, rng() % 6);
      if (!IsTraversable(esdf, s, options) || !IsTraversable(esdf, g, options)) continue;
      std::vector<Eigen::Vector3i> path;
      const AStarSummary summary =
          FindPath(esdf, grid.spec().Centre(s), grid.spec().Centre(g), options, &path);
      const double reference = DijkstraLength(esdf, s, g, options);
      if (std::isinf(reference)) {
        EXPECT_EQ(summary.status, AStarStatus::kNoPath);
        continue;
      }
      ASSERT_TRUE(summary.ok()) << summary.message;
      EXPECT_NEAR(summary.path_length_m, reference, 1e-9) << "seed " << seed;
      ASSERT_EQ(path.front(), s);
      ASSERT_EQ(path.back(), g);
      for (size_t i = 1; i < path.size(); ++i) {
        EXPECT_LE((path[i] - path[i - 1]).cwiseAbs().maxCoeff(), 1);
        EXPECT_TRUE(IsTraversable(esdf, path[i], options));
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, 60);
}

TEST(AStarTest, WeightedHeuristicStaysWithinItsBound) {
  AStarOptions options;
  options.clearance_m = 0.0;
  const OccupancyGrid grid = test::RandomGrid({30, 20, 4}, 0.1, 0.2, 77);
  const Esdf esdf = Esdf::Compute(grid);
  for (double weight : {1.5, 3.0}) {
    options.heuristic_weight = weight;
    for (uint32_t t = 0; t < 10; ++t) {
      const Eigen::Vector3i s(t, 1, 1), g(29 - t, 18, 2);
      if (!IsTraversable(esdf, s, options) || !IsTraversable(esdf, g, options)) continue;
      std::vector<Eigen::Vector3i> path;
      const AStarSummary summary =
          FindPath(esdf, grid.spec().Centre(s), grid.spec().Centre(g), options, &path);
      const double reference = DijkstraLength(esdf, s, g, options);
      if (std::isinf(reference)) continue;
      ASSERT_TRUE(summary.ok());
      EXPECT_GE(summary.path_length_m, reference - 1e-9);
      EXPECT_LE(summary.path_length_m, weight * reference + 1e-9);
    }
  }
}

// A 4 x 2 x 1 m box with a wall across x = 2 m; `gap` opens its upper half (y > 1 m).
Esdf WallMap(bool gap) {
  const GridSpec spec = GridSpec::FromBounds({0, 0, 0}, {4, 2, 1}, 0.1);
  OccupancyGrid grid(spec);
  for (int k = 0; k < spec.dims.z(); ++k)
    for (int j = 0; j < spec.dims.y(); ++j)
      for (int i = 19; i <= 20; ++i)
        if (!(gap && j >= 10)) grid.SetOccupied({i, j, k});
  return Esdf::Compute(grid);
}

TEST(AStarTest, NoPathThroughAWallAndThroughTheDoorWhenThereIsOne) {
  AStarOptions options;
  options.clearance_m = 0.2;
  std::vector<Eigen::Vector3i> path;
  const Esdf closed = WallMap(false);
  const AStarSummary none = FindPath(closed, {0.5, 1.0, 0.5}, {3.5, 1.0, 0.5}, options, &path);
  EXPECT_EQ(none.status, AStarStatus::kNoPath);
  EXPECT_TRUE(path.empty());
  EXPECT_NE(none.message.find("no path"), std::string::npos);
  const Esdf open = WallMap(true);
  const AStarSummary door = FindPath(open, {0.5, 1.0, 0.5}, {3.5, 1.0, 0.5}, options, &path);
  ASSERT_TRUE(door.ok());
  bool through_door = false;
  for (const auto& v : path) {
    if (v.x() == 19 || v.x() == 20) through_door = v.y() >= 10;
    EXPECT_GE(open.At(v), options.clearance_m);
  }
  EXPECT_TRUE(through_door);
}

TEST(AStarTest, ClearErrorsForBadStartAndGoalAndLimits) {
  const Esdf esdf = WallMap(true);
  AStarOptions options;
  std::vector<Eigen::Vector3i> path;
  EXPECT_EQ(FindPath(esdf, {-1, 1, 0.5}, {3.5, 1, 0.5}, options, &path).status,
            AStarStatus::kStartOutsideMap);
  EXPECT_EQ(FindPath(esdf, {0.5, 1, 0.5}, {3.5, 9, 0.5}, options, &path).status,
            AStarStatus::kGoalOutsideMap);
  const AStarSummary blocked = FindPath(esdf, {1.95, 0.5, 0.5}, {3.5, 1, 0.5}, options, &path);
  EXPECT_EQ(blocked.status, AStarStatus::kStartBlocked);
  EXPECT_NE(blocked.message.find("start (1.95, 0.5, 0.5) is blocked"), std::string::npos)
      << blocked.message;
  EXPECT_EQ(FindPath(esdf, {0.5, 1, 0.5}, {2.0, 0.5, 0.5}, options, &path).status,
            AStarStatus::kGoalBlocked);
  options.max_expansions = 10;
  EXPECT_EQ(FindPath(esdf, {0.5, 1, 0.5}, {3.5, 1, 0.5}, options, &path).status,
            AStarStatus::kExpansionLimit);
  options = AStarOptions();
  options.min_z_m = 0.3;
  options.max_z_m = 0.6;
  const AStarSummary band = FindPath(esdf, {0.5, 1, 0.5}, {3.5, 1, 0.5}, options, &path);
  ASSERT_TRUE(band.ok());
  for (const auto& v : path)
    EXPECT_TRUE(esdf.spec().Centre(v).z() >= 0.3 && esdf.spec().Centre(v).z() <= 0.6);
  EXPECT_EQ(FindPath(esdf, {0.5, 1, 0.9}, {3.5, 1, 0.5}, options, &path).status,
            AStarStatus::kStartBlocked);
}

TEST(AStarTest, ReusedSearchGivesTheSameAnswers) {
  const Esdf esdf = WallMap(true);
  AStarSearch search(esdf, AStarOptions());
  std::vector<Eigen::Vector3i> first, again;
  const AStarSummary a = search.Find({0.5, 1, 0.5}, {3.5, 1, 0.5}, &first);
  search.Find({0.5, 0.3, 0.5}, {3.5, 1.7, 0.5}, &again);
  const AStarSummary b = search.Find({0.5, 1, 0.5}, {3.5, 1, 0.5}, &again);
  EXPECT_EQ(first, again);
  EXPECT_EQ(a.expansions, b.expansions);
}

}  // namespace
}  // namespace eva
