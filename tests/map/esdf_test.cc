#include "eva/map/esdf.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "eva/common/error.h"
#include "random_grid.h"
#include "test_util.h"

namespace eva {
namespace {

// Brute force: the signed distance of voxel v, considering only voxels in the
// box [lo, hi), by the definition in esdf.h.
double BruteForceSigned(const OccupancyGrid& grid, const Eigen::Vector3i& v,
                        const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, double far) {
  const GridSpec& s = grid.spec();
  const bool inside = grid.IsOccupied(v);
  double best = std::numeric_limits<double>::infinity();
  for (int k = lo.z(); k < hi.z(); ++k)
    for (int j = lo.y(); j < hi.y(); ++j)
      for (int i = lo.x(); i < hi.x(); ++i) {
        if (grid.IsOccupied(Eigen::Vector3i(i, j, k)) == inside) continue;
        best = std::min(best, (Eigen::Vector3i(i, j, k) - v).cast<double>().squaredNorm());
      }
  if (std::isinf(best)) return inside ? -far : far;
  const double d = std::sqrt(best) * s.resolution_m - 0.5 * s.resolution_m;
  return inside ? -d : d;
}

// Sets the voxels of the box [lo, hi) occupied or free.
void SetBlock(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, bool occupied,
              OccupancyGrid* grid) {
  for (int k = lo.z(); k < hi.z(); ++k)
    for (int j = lo.y(); j < hi.y(); ++j)
      for (int i = lo.x(); i < hi.x(); ++i) grid->SetOccupied(Eigen::Vector3i(i, j, k), occupied);
}

void ExpectMatchesBruteForce(const OccupancyGrid& grid, const Esdf& esdf, const Eigen::Vector3i& lo,
                             const Eigen::Vector3i& hi) {
  for (int k = lo.z(); k < hi.z(); ++k)
    for (int j = lo.y(); j < hi.y(); ++j)
      for (int i = lo.x(); i < hi.x(); ++i) {
        const Eigen::Vector3i v(i, j, k);
        const double expected = BruteForceSigned(grid, v, lo, hi, esdf.far_distance_m());
        ASSERT_NEAR(esdf.At(v), expected, 2e-6 * std::max(1.0, std::abs(expected)))
            << "voxel " << v.transpose();
      }
}

struct RandomCase {
  Eigen::Vector3i dims;
  double fill;
  uint32_t seed;
};

class EsdfRandomTest : public ::testing::TestWithParam<RandomCase> {};

TEST_P(EsdfRandomTest, EqualsBruteForceNearestObstacle) {
  const RandomCase c = GetParam();
  const OccupancyGrid grid = test::RandomGrid(c.dims, 0.1, c.fill, c.seed);
  EsdfSummary summary;
  const Esdf esdf = Esdf::Compute(grid, &summary);
  EXPECT_EQ(summary.voxels, grid.spec().NumVoxels());
  EXPECT_EQ(summary.occupied_voxels, grid.CountOccupied());
  ExpectMatchesBruteForce(grid, esdf, Eigen::Vector3i::Zero(), c.dims);
}

INSTANTIATE_TEST_SUITE_P(
    Grids, EsdfRandomTest,
    ::testing::Values(RandomCase{{13, 9, 7}, 0.02, 1}, RandomCase{{13, 9, 7}, 0.1, 2},
                      RandomCase{{20, 17, 11}, 0.01, 3}, RandomCase{{20, 17, 11}, 0.5, 4},
                      RandomCase{{9, 11, 13}, 0.9, 5}, RandomCase{{37, 6, 5}, 0.03, 6},
                      RandomCase{{1, 30, 4}, 0.05, 7}, RandomCase{{40, 1, 1}, 0.05, 8},
                      RandomCase{{3, 3, 40}, 0.02, 9},
                      // Runs of one kind longer than the brute-force limit
                      // of the line transform along y and z (the envelope).
                      RandomCase{{6, 48, 40}, 0.003, 10}, RandomCase{{6, 48, 40}, 0.97, 11}));

// A grid whose occupancy does not change along `axis` (a random pattern in
// the other two, repeated), but in the slices along it listed in `changed`,
// which get more obstacles of their own: maps extruded along an axis, for
// which the transform copies repeated slices and leaves lines constant along
// the axis as they are.
OccupancyGrid ExtrudedGrid(const Eigen::Vector3i& dims, int axis, const std::vector<int>& changed,
                           uint32_t seed) {
  const OccupancyGrid pattern = test::RandomGrid(dims, 0.1, 0.08, seed);
  const OccupancyGrid extra = test::RandomGrid(dims, 0.1, 0.2, seed + 1);
  OccupancyGrid grid(pattern.spec());
  for (int64_t i = 0; i < grid.spec().NumVoxels(); ++i) {
    Eigen::Vector3i v = grid.spec().VoxelOfIndex(i);
    const bool changed_slice = std::count(changed.begin(), changed.end(), v[axis]) > 0;
    if (changed_slice && extra.IsOccupied(i)) grid.SetOccupied(i);
    v[axis] = 0;
    if (pattern.IsOccupied(grid.spec().Index(v))) grid.SetOccupied(i);
  }
  return grid;
}

TEST(EsdfTest, ExtrudedGridsEqualBruteForce) {
  for (int axis = 0; axis < 3; ++axis) {
    for (const std::vector<int>& changed : {std::vector<int>{}, std::vector<int>{0, 4, 5, 9}}) {
      SCOPED_TRACE("axis " + std::to_string(axis) + ", " + std::to_string(changed.size()) +
                   " changed slices");
      const OccupancyGrid grid = ExtrudedGrid({17, 13, 11}, axis, changed, 21 + axis);
      ExpectMatchesBruteForce(grid, Esdf::Compute(grid), Eigen::Vector3i::Zero(), {17, 13, 11});
      // A box whose slices repeat inside it but not beyond.
      Esdf esdf = Esdf::Compute(grid);
      const Eigen::Vector3i lo(2, 1, 5), hi(15, 12, 9);
      esdf.RecomputeBox(grid, lo, hi);
      ExpectMatchesBruteForce(grid, esdf, lo, hi);
    }
  }
}

TEST(EsdfTest, SubBoxUsesOnlyObstaclesInsideAndKeepsTheRest) {
  const OccupancyGrid grid = test::RandomGrid({24, 19, 10}, 0.2, 0.04, 11);
  Esdf esdf = Esdf::Compute(grid);
  const Esdf before = esdf;
  const Eigen::Vector3i lo(5, 3, 2), hi(17, 12, 9);
  EsdfSummary summary;
  esdf.RecomputeBox(grid, lo, hi, &summary);
  EXPECT_EQ(summary.voxels, 12 * 9 * 7);
  ExpectMatchesBruteForce(grid, esdf, lo, hi);
  int changed_outside = 0;
  for (int64_t i = 0; i < grid.spec().NumVoxels(); ++i) {
    const Eigen::Vector3i v = grid.spec().VoxelOfIndex(i);
    const bool in_box = (v.array() >= lo.array()).all() && (v.array() < hi.array()).all();
    if (!in_box && esdf.At(i) != before.At(i)) ++changed_outside;
  }
  EXPECT_EQ(changed_outside, 0);
}

// The local update after obstacles are added equals the full transform of the
// new grid (brute force) wherever the planner looks: free voxels nearer than
// the radius exactly, farther ones at least the radius; newly occupied voxels
// negative. Repeated updates accumulate (as sensing does).
TEST(EsdfTest, UpdateAfterAddingObstaclesIsExactWithinTheRadius) {
  const double radius = 0.35;
  std::mt19937 rng(11);
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    OccupancyGrid grid = test::RandomGrid({22, 17, 9}, 0.1, 0.02, seed);
    Esdf esdf = Esdf::Compute(grid);
    std::vector<float> scratch;
    for (int update = 0; update < 3; ++update) {
      // Add a random block of obstacles.
      std::uniform_int_distribution<int> x(0, 18), y(0, 13), z(0, 6);
      const Eigen::Vector3i lo(x(rng), y(rng), z(rng));
      const Eigen::Vector3i hi = lo + Eigen::Vector3i(3, 2, 2);
      SetBlock(lo, hi, true, &grid);
      esdf.UpdateAfterAddingObstacles(grid, lo, hi, radius, nullptr, &scratch);
      const Eigen::Vector3i dims = grid.spec().dims;
      for (int k = 0; k < dims.z(); ++k)
        for (int j = 0; j < dims.y(); ++j)
          for (int i = 0; i < dims.x(); ++i) {
            const Eigen::Vector3i v(i, j, k);
            const double truth =
                BruteForceSigned(grid, v, Eigen::Vector3i::Zero(), dims, esdf.far_distance_m());
            if (!grid.IsOccupied(v)) {
              if (truth < radius) {
                ASSERT_NEAR(esdf.At(v), truth, 1e-5) << "free voxel " << v.transpose();
              } else {
                ASSERT_GE(esdf.At(v), radius - 1e-5) << "free voxel " << v.transpose();
              }
            } else {
              ASSERT_LT(esdf.At(v), 0.0) << "occupied voxel " << v.transpose();
            }
          }
    }
  }
}

// Filling the cavity of a thick hollow block: the new voxels' nearest free
// voxels lie beyond the shell, outside the first box the update resolves
// depths in, so it must grow that box. Every newly occupied voxel shallower
// than the radius then has the full transform's depth, bit for bit, and
// every free voxel nearer than the radius its distance.
TEST(EsdfTest, UpdateAfterFillingACavityResolvesItsDepth) {
  OccupancyGrid grid(GridSpec{Eigen::Vector3d::Zero(), 0.1, {40, 40, 40}});
  SetBlock({8, 8, 8}, {32, 32, 32}, true, &grid);
  const Eigen::Vector3i lo(14, 14, 14), hi(26, 26, 26);
  SetBlock(lo, hi, false, &grid);
  Esdf esdf = Esdf::Compute(grid);
  SetBlock(lo, hi, true, &grid);
  const double radius = 1.5;
  esdf.UpdateAfterAddingObstacles(grid, lo, hi, radius);
  const Esdf truth = Esdf::Compute(grid);
  int64_t checked = 0;
  for (int64_t i = 0; i < grid.spec().NumVoxels(); ++i) {
    if (std::abs(truth.At(i)) >= radius) continue;
    const Eigen::Vector3i v = grid.spec().VoxelOfIndex(i);
    const bool in_cavity = (v.array() >= lo.array()).all() && (v.array() < hi.array()).all();
    if (truth.At(i) > 0.0f || in_cavity) {
      ASSERT_EQ(esdf.At(i), truth.At(i)) << v.transpose();
      checked += in_cavity;
    }
  }
  EXPECT_EQ(checked, 12 * 12 * 12);
}

// After obstacles are added and removed in a box, the general update equals
// the full transform of the new grid (brute force) at every voxel whose
// distance, of either sign, is below the radius, and is at least the radius
// in magnitude elsewhere, with the right sign. Removing starts from a grid
// mostly occupied (as unseen space is to the local planner), so distances
// grow, which the adding-only update cannot do.
TEST(EsdfTest, UpdateAfterChangeIsExactWithinTheRadiusAfterAddingAndRemoving) {
  const double radius = 0.35;
  std::mt19937 rng(12);
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    OccupancyGrid grid = test::RandomGrid({22, 17, 9}, 0.1, seed % 2 ? 0.8 : 0.05, seed);
    Esdf esdf = Esdf::Compute(grid);
    std::vector<float> scratch;
    for (int update = 0; update < 4; ++update) {
      std::uniform_int_distribution<int> x(0, 16), y(0, 11), z(0, 4);
      const Eigen::Vector3i lo(x(rng), y(rng), z(rng));
      const Eigen::Vector3i hi = lo + Eigen::Vector3i(5, 4, 3);
      const bool occupy = update % 2 == 1;
      SetBlock(lo, hi, occupy, &grid);
      esdf.UpdateAfterChange(grid, lo, hi, radius, nullptr, &scratch);
      const Eigen::Vector3i dims = grid.spec().dims;
      for (int k = 0; k < dims.z(); ++k)
        for (int j = 0; j < dims.y(); ++j)
          for (int i = 0; i < dims.x(); ++i) {
            const Eigen::Vector3i v(i, j, k);
            const double truth =
                BruteForceSigned(grid, v, Eigen::Vector3i::Zero(), dims, esdf.far_distance_m());
            if (std::abs(truth) < radius) {
              ASSERT_NEAR(esdf.At(v), truth, 1e-5) << "voxel " << v.transpose();
            } else if (truth > 0.0) {
              ASSERT_GE(esdf.At(v), radius - 1e-5) << "voxel " << v.transpose();
            } else {
              ASSERT_LE(esdf.At(v), -radius + 1e-5) << "voxel " << v.transpose();
            }
          }
    }
  }
}

TEST(EsdfTest, EmptyAndFullGridsGiveTheFarDistance) {
  GridSpec spec = GridSpec::FromBounds({0, 0, 0}, {1, 2, 3}, 0.1);
  OccupancyGrid empty(spec);
  const Esdf e = Esdf::Compute(empty);
  EXPECT_GT(e.far_distance_m(), (spec.MaxCorner() - spec.origin_m).norm());
  EXPECT_EQ(e.At(Eigen::Vector3i(3, 4, 5)), static_cast<float>(e.far_distance_m()));
  OccupancyGrid full(spec);
  for (int64_t i = 0; i < spec.NumVoxels(); ++i) full.SetOccupied(i);
  EXPECT_EQ(Esdf::Compute(full).At(Eigen::Vector3i(0, 0, 0)),
            -static_cast<float>(e.far_distance_m()));
}

TEST(EsdfTest, SingleObstacleGivesTheClosedFormDistance) {
  // One occupied voxel at the centre of a 21^3 grid: d(v) = |v - c| res - res/2.
  GridSpec spec = GridSpec::FromBounds({0, 0, 0}, {2.1, 2.1, 2.1}, 0.1);
  OccupancyGrid grid(spec);
  grid.SetOccupied(Eigen::Vector3i(10, 10, 10));
  const Esdf esdf = Esdf::Compute(grid);
  EXPECT_NEAR(esdf.At(Eigen::Vector3i(10, 10, 10)), -0.05, 1e-6);
  EXPECT_NEAR(esdf.At(Eigen::Vector3i(11, 10, 10)), 0.05, 1e-6);
  EXPECT_NEAR(esdf.At(Eigen::Vector3i(0, 0, 0)), std::sqrt(300.0) * 0.1 - 0.05, 1e-5);
  EXPECT_NEAR(esdf.At(Eigen::Vector3i(13, 14, 10)), 0.5 - 0.05, 1e-6);
}

TEST(EsdfTest, RejectsAMismatchedGridAndBadValues) {
  const OccupancyGrid a = test::RandomGrid({5, 5, 5}, 0.1, 0.1, 1);
  const OccupancyGrid b = test::RandomGrid({6, 5, 5}, 0.1, 0.1, 1);
  Esdf esdf = Esdf::Compute(a);
  EXPECT_THROW(esdf.RecomputeBox(b, {0, 0, 0}, {5, 5, 5}), Error);
  EXPECT_THROW(Esdf::FromValues(a.spec(), std::vector<float>(3, 0.0f)), Error);
  std::vector<float> values(a.spec().NumVoxels(), 1.0f);
  values[7] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(Esdf::FromValues(a.spec(), values), Error);
}

}  // namespace
}  // namespace eva
