#include "eva/map/grid_spec.h"

#include <gtest/gtest.h>

#include "eva/common/error.h"

namespace eva {
namespace {

TEST(GridSpecTest, FromBoundsRoundsUpToWholeVoxels) {
  const GridSpec s = GridSpec::FromBounds({-20, -2.5, 0}, {20, 2.5, 3}, 0.1);
  EXPECT_EQ(s.dims, Eigen::Vector3i(400, 50, 30));
  EXPECT_EQ(s.NumVoxels(), 600000);
  const GridSpec t = GridSpec::FromBounds({0, 0, 0}, {1.05, 1, 1}, 0.1);
  EXPECT_EQ(t.dims.x(), 11);
  EXPECT_NEAR(t.MaxCorner().x(), 1.1, 1e-12);
}

TEST(GridSpecTest, IndexAndCentreRoundTrip) {
  const GridSpec s = GridSpec::FromBounds({-1, -2, -3}, {1, 2, 3}, 0.25);
  for (int64_t i : {int64_t{0}, int64_t{17}, s.NumVoxels() - 1}) {
    const Eigen::Vector3i v = s.VoxelOfIndex(i);
    EXPECT_EQ(s.Index(v), i);
    EXPECT_EQ(s.VoxelOf(s.Centre(v)), v);
  }
  EXPECT_FALSE(s.Contains(Eigen::Vector3d(1.0, 0, 0)));  // The max face is outside.
  EXPECT_TRUE(s.Contains(Eigen::Vector3d(-1.0, -2.0, -3.0)));
}

TEST(GridSpecTest, AlignedAroundPutsEveryPointInsideOnMultiplesOfTheResolution) {
  const GridSpec s = GridSpec::AlignedAround({-0.33, 0.0, 1.2}, {0.71, 0.5, 1.2}, 0.1);
  EXPECT_NEAR(s.origin_m.x(), -0.4, 1e-12);
  EXPECT_NEAR(s.origin_m.z(), 1.2, 1e-12);
  EXPECT_TRUE(s.Contains(Eigen::Vector3d(0.71, 0.5, 1.2)));
  EXPECT_TRUE(s.Contains(Eigen::Vector3d(-0.33, 0.0, 1.2)));
}

TEST(GridSpecTest, RejectsBadResolutionAndEmptyBounds) {
  EXPECT_THROW(GridSpec::FromBounds({0, 0, 0}, {1, 1, 1}, 0.0), Error);
  EXPECT_THROW(GridSpec::FromBounds({0, 0, 0}, {1, 1, 1}, -0.1), Error);
  EXPECT_THROW(GridSpec::FromBounds({0, 0, 0}, {1, 0, 1}, 0.1), Error);
  EXPECT_THROW(GridSpec::AlignedAround({0, 0, 0}, {1, 1, 1}, std::nan("")), Error);
}

TEST(GridSpecTest, MemoryBudgetNamesTheSizeNeeded) {
  const GridSpec s = GridSpec::FromBounds({0, 0, 0}, {1000, 1000, 100}, 0.05);
  try {
    s.CheckMemoryBudget(4e9, "big.pcd");
    FAIL() << "expected eva::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("big.pcd"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("GB"), std::string::npos);
  }
  EXPECT_NO_THROW(GridSpec::FromBounds({0, 0, 0}, {10, 10, 3}, 0.1).CheckMemoryBudget(4e9, "x"));
}

}  // namespace
}  // namespace eva
