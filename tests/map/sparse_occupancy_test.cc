// SparseOccupancy against a dense grid holding the same voxels, and moving
// windows (OccupancyGrid::Shift, Esdf::ShiftWindow) against the world they
// move over.
#include "eva/map/sparse_occupancy.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "eva/common/error.h"
#include "eva/map/esdf.h"
#include "eva/map/obstacle_geometry.h"
#include "random_grid.h"

namespace eva {
namespace {

// A world of sparse obstacles: pillars and boxes in a 96 x 80 x 12 grid.
OccupancyGrid World(uint32_t seed) {
  GridSpec spec;
  spec.origin_m = {-3.0, 1.0, 0.0};
  spec.resolution_m = 0.1;
  spec.dims = {96, 80, 12};
  OccupancyGrid grid(spec);
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> x(0, 95), y(0, 79), size(1, 4);
  for (int n = 0; n < 30; ++n) {
    const int cx = x(rng), cy = y(rng), s = size(rng), h = size(rng) * 3;
    for (int k = 0; k < std::min(h, 12); ++k)
      for (int j = std::max(0, cy - s); j < std::min(80, cy + s); ++j)
        for (int i = std::max(0, cx - s); i < std::min(96, cx + s); ++i)
          grid.SetOccupied({i, j, k});
  }
  return grid;
}

TEST(SparseOccupancyTest, HoldsTheVoxelsOfTheGridItWasMadeFrom) {
  const OccupancyGrid dense = test::RandomGrid({37, 20, 18}, 0.1, 0.03, 5);
  const SparseOccupancy sparse = SparseOccupancy::FromGrid(dense);
  EXPECT_EQ(sparse.CountOccupied(), dense.CountOccupied());
  const GridSpec& s = dense.spec();
  for (int k = -1; k <= s.dims.z(); ++k)
    for (int j = -1; j <= s.dims.y(); ++j)
      for (int i = -1; i <= s.dims.x(); ++i) {
        const Eigen::Vector3i v(i, j, k);
        ASSERT_EQ(sparse.IsOccupied(v), s.Contains(v) && dense.IsOccupied(v)) << v.transpose();
      }
  // 37 x 20 x 18 voxels: 3 x 2 x 2 blocks, each with some obstacle.
  EXPECT_EQ(sparse.blocks(), 12);
  EXPECT_DOUBLE_EQ(sparse.bytes(), SparseOccupancy::BlockBytes(12));
  // A box's occupied voxels, each once, and only those.
  std::set<std::tuple<int, int, int>> seen;
  const Eigen::Vector3i lo(5, -3, 4), hi(30, 17, 40);
  sparse.ForEachOccupied(lo, hi, [&](const Eigen::Vector3i& v) {
    EXPECT_TRUE(seen.insert({v.x(), v.y(), v.z()}).second);
    EXPECT_TRUE(dense.IsOccupied(v));
  });
  int64_t expected = 0;
  for (int k = 4; k < 18; ++k)
    for (int j = 0; j < 17; ++j)
      for (int i = 5; i < 30; ++i) expected += dense.IsOccupied({i, j, k});
  EXPECT_EQ(static_cast<int64_t>(seen.size()), expected);
  // A box of more block places than there are blocks is walked over the
  // blocks, in the same order as the box's walk over its places.
  std::vector<Eigen::Vector3i> walked, listed;
  sparse.ForEachOccupied(Eigen::Vector3i::Zero(), s.dims,
                         [&](const Eigen::Vector3i& v) { walked.push_back(v); });
  sparse.ForEachOccupied(Eigen::Vector3i::Constant(-1000), Eigen::Vector3i::Constant(100000),
                         [&](const Eigen::Vector3i& v) { listed.push_back(v); });
  EXPECT_EQ(listed, walked);
  EXPECT_EQ(static_cast<int64_t>(walked.size()), dense.CountOccupied());
}

TEST(SparseOccupancyTest, CopiesAWindowOnItsLatticeAndRefusesOneOffIt) {
  const OccupancyGrid dense = World(1);
  const SparseOccupancy sparse = SparseOccupancy::FromGrid(dense);
  GridSpec window = dense.spec().Shifted({40, -5, 2});
  window.dims = {30, 30, 8};
  OccupancyGrid copy(window);
  sparse.CopyInto(&copy);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 30; ++i) {
        const Eigen::Vector3i w(i + 40, j - 5, k + 2);
        ASSERT_EQ(copy.IsOccupied({i, j, k}), dense.spec().Contains(w) && dense.IsOccupied(w));
      }
  GridSpec off = window;
  off.origin_m.x() += 0.05;
  OccupancyGrid bad(off);
  EXPECT_THROW(sparse.CopyInto(&bad), Error);
  SparseOccupancy map(dense.spec());
  EXPECT_THROW(map.Set({96, 0, 0}), Error);
  GridSpec huge = dense.spec();
  huge.dims = {static_cast<int>(SparseOccupancy::kMaxDims) + 1, 2, 2};
  EXPECT_THROW(SparseOccupancy{huge}, Error);
}

TEST(SparseOccupancyTest, RasterizesTheVoxelsADenseGridGets) {
  ObstacleGeometry obstacles;
  obstacles.points = {{0.05, 1.15, 0.25}, {2.0, 3.0, 0.5}, {50, 50, 50}};
  obstacles.boxes = {
      Eigen::AlignedBox3d(Eigen::Vector3d(-1, 1.5, 0), Eigen::Vector3d(0.3, 2.2, 0.7))};
  obstacles.triangles = {{{1, 2, 0.1}, {3, 2.5, 0.9}, {2, 4, 0.4}}};
  OccupancyGrid dense(World(2).spec());
  SparseOccupancy sparse(dense.spec());
  const RasterizeSummary a = Rasterize(obstacles, &dense);
  const RasterizeSummary b = Rasterize(obstacles, &sparse);
  EXPECT_EQ(a.points_outside, b.points_outside);
  EXPECT_EQ(a.points_outside, 1);
  EXPECT_EQ(sparse.CountOccupied(), dense.CountOccupied());
  EXPECT_EQ(SparseOccupancy::FromGrid(dense).CountOccupied(), sparse.CountOccupied());
  dense.Fill(false);
  EXPECT_EQ(dense.CountOccupied(), 0);
}

TEST(SparseOccupancyTest, InflatesToTheVoxelsADenseGridInflatesTo) {
  // A sparse world (stamped) and a dense one (the distance transform) for
  // each radius; below one voxel nothing changes.
  for (const double radius_m : {0.05, 0.1, 0.17, 0.35}) {
    for (const double density : {0.002, 0.2}) {
      OccupancyGrid dense = test::RandomGrid({40, 35, 20}, 0.1, density, 11);
      SparseOccupancy sparse = SparseOccupancy::FromGrid(dense);
      const int64_t added_dense = dense.Inflate(radius_m);
      const int64_t added_sparse = sparse.Inflate(radius_m).value();
      EXPECT_EQ(added_sparse, added_dense) << radius_m << " " << density;
      EXPECT_EQ(added_dense == 0, radius_m < 0.1) << radius_m;
      OccupancyGrid back(dense.spec());
      sparse.CopyInto(&back);
      ASSERT_EQ(back.cells(), dense.cells()) << radius_m << " " << density;
    }
  }
  // Refused, the map unchanged, when it could need more blocks than allowed:
  // one voxel, 0.35 m at 0.1 m reaches into the 26 blocks around its own.
  GridSpec spec;
  spec.resolution_m = 0.1;
  spec.dims = {64, 64, 64};
  SparseOccupancy one(spec);
  one.Set({32, 32, 32});
  EXPECT_FALSE(one.Inflate(0.35, 26).has_value());
  EXPECT_EQ(one.CountOccupied(), 1);
  EXPECT_EQ(one.Inflate(0.35, 27).value(), static_cast<int64_t>(InflationBall(0.35, 0.1).size()));
  EXPECT_EQ(one.blocks(), 8);  // The voxel sits on a block corner.
}

TEST(WindowShiftTest, AShiftedGridHoldsTheWorldWhereItStillCoversIt) {
  const OccupancyGrid world = World(3);
  for (const Eigen::Vector3i& offset :
       {Eigen::Vector3i(7, 0, 0), Eigen::Vector3i(-3, 5, 0), Eigen::Vector3i(2, -4, 1),
        Eigen::Vector3i(0, 0, -2), Eigen::Vector3i(40, 0, 0)}) {
    GridSpec spec = world.spec().Shifted({20, 20, 2});
    spec.dims = {30, 25, 6};
    OccupancyGrid window(spec);
    SparseOccupancy::FromGrid(world).CopyInto(&window);
    window.Shift(offset, true);
    EXPECT_EQ(window.spec(), spec.Shifted(offset));
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 25; ++j)
        for (int i = 0; i < 30; ++i) {
          const Eigen::Vector3i v(i, j, k), old = v + offset;
          const bool kept = (old.array() >= 0).all() && (old.array() < spec.dims.array()).all();
          const Eigen::Vector3i w = v + offset + Eigen::Vector3i(20, 20, 2);
          ASSERT_EQ(window.IsOccupied(v), kept ? world.IsOccupied(w) : true)
              << offset.transpose() << " at " << v.transpose();
        }
  }
}

// A window moved over the world in random steps, its entering voxels filled
// from the world: at every voxel whose nearest obstacle within the radius
// lies in the window (those at least the radius inside it), the field is
// the world's, to the bit; no free voxel ever reads nearer than the world's
// nearest obstacle; and deep inside, the far ones read at least the radius.
TEST(WindowShiftTest, AShiftedFieldIsTheWorldsWithinTheRadius) {
  for (uint32_t seed : {4u, 5u, 6u}) {
    const OccupancyGrid world = World(seed);
    const SparseOccupancy sparse = SparseOccupancy::FromGrid(world);
    const Esdf truth = Esdf::Compute(world);
    const double radius = 0.6;
    const int pad = 7;  // Voxels: ceil(radius / resolution) + 1.
    GridSpec spec = world.spec().Shifted({10, 10, 0});
    spec.dims = {40, 36, 12};
    OccupancyGrid window(spec);
    sparse.CopyInto(&window);
    Esdf field = Esdf::Compute(window);
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> step(-6, 6);
    Eigen::Vector3i at(10, 10, 0);
    int checked = 0;
    for (int move = 0; move < 12; ++move) {
      Eigen::Vector3i offset(step(rng), step(rng), 0);
      offset = ((at + offset).cwiseMax(0).cwiseMin(Eigen::Vector3i(56, 44, 0))) - at;
      at += offset;
      window.Shift(offset);
      sparse.CopyInto(&window);  // The entering voxels (and the rest, the same).
      field.ShiftWindow(window, offset, radius);
      ASSERT_EQ(field.spec(), window.spec());
      for (int k = 0; k < 12; ++k)
        for (int j = 0; j < 36; ++j)
          for (int i = 0; i < 40; ++i) {
            const Eigen::Vector3i v(i, j, k), w = v + at;
            const float expected = truth.At(w), got = field.At(v);
            if (!window.IsOccupied(v)) {
              ASSERT_GE(got, expected);
            }
            const bool inside = i >= pad && j >= pad && i < 40 - pad && j < 36 - pad;
            if (!inside) continue;
            if (std::abs(expected) < radius) {
              ASSERT_EQ(got, expected)
                  << "seed " << seed << " move " << move << " at " << v.transpose();
              ++checked;
            } else {
              ASSERT_GE(std::abs(got), radius);
            }
          }
    }
    EXPECT_GT(checked, 10000);
  }
}

}  // namespace
}  // namespace eva
