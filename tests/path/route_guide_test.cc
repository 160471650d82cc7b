// Guides along a route: the route itself where A* may go, A* around the
// stretches it may not, and the reference slowed in the route's turns.
#include "eva/path/route_guide.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eva/map/esdf.h"
#include "eva/map/occupancy_grid.h"

namespace eva {
namespace {

// A 10 x 4 x 2 m grid at 0.1 m with an optional pillar of radius 0.4 m at
// (5, 2), full height.
Esdf World(bool pillar) {
  GridSpec spec;
  spec.origin_m = Eigen::Vector3d::Zero();
  spec.resolution_m = 0.1;
  spec.dims = Eigen::Vector3i(100, 40, 20);
  OccupancyGrid grid(spec);
  if (pillar) {
    for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
      const Eigen::Vector3d c = spec.Centre(spec.VoxelOfIndex(i));
      if ((c.head<2>() - Eigen::Vector2d(5, 2)).norm() <= 0.4) grid.SetOccupied(i, true);
    }
  }
  return Esdf::Compute(grid);
}

double DistanceToSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double t = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + t * d - p).norm();
}

TEST(RouteGuideTest, FollowsAFreeRouteExactlyWithItsArcLengths) {
  const Esdf esdf = World(false);
  AStarOptions astar;
  AStarSearch search(esdf, astar);
  const Route route({{1, 1, 1}, {9, 1, 1}, {9, 3, 1}});
  RouteGuideSummary s;
  RouteGuideOptions o;
  const GuidePath guide = MakeRouteGuide(&search, esdf, route, {1, 1.2, 1}, 0.0, astar, o, &s);
  ASSERT_TRUE(s.ok()) << s.astar.message;
  EXPECT_EQ(s.repaired_stretches, 0);
  EXPECT_EQ(s.astar.expansions, 0);
  ASSERT_EQ(s.arc_m.size(), guide.points.size());
  EXPECT_TRUE(guide.points.front().isApprox(Eigen::Vector3d(1, 1.2, 1)));
  EXPECT_TRUE(guide.points.back().isApprox(route.back()));
  EXPECT_NEAR(s.arc_m.back(), route.length_m(), 1e-9);
  for (size_t i = 1; i < guide.points.size(); ++i) {
    EXPECT_GE(s.arc_m[i], s.arc_m[i - 1]);
    EXPECT_LE((guide.points[i] - guide.points[i - 1]).norm(), o.spacing_m + 1e-9);
    // Past the join, every point lies on the route at its arc length.
    if (s.arc_m[i] > 0.0) {
      EXPECT_LT((guide.points[i] - route.At(s.arc_m[i])).norm(), 1e-9);
    }
  }
}

TEST(RouteGuideTest, RepairsOnlyTheStretchThroughAnObstacle) {
  const Esdf esdf = World(true);
  AStarOptions astar;
  AStarSearch search(esdf, astar);
  const Route route({{1, 2, 1}, {9, 2, 1}});  // Straight through the pillar.
  RouteGuideSummary s;
  const GuidePath guide = MakeRouteGuide(&search, esdf, route, route.front(), 0.0, astar, {}, &s);
  ASSERT_TRUE(s.ok()) << s.astar.message;
  EXPECT_EQ(s.repaired_stretches, 1);
  EXPECT_GT(s.astar.expansions, 0);
  // The blocked stretch: within 0.4 + 0.3 m of the pillar's axis, so about
  // 1.4 m of route, give or take a voxel at each end.
  EXPECT_NEAR(s.repaired_length_m, 1.4, 0.3);
  int off_route = 0;
  for (const Eigen::Vector3d& p : guide.points) {
    EXPECT_TRUE(IsTraversable(esdf, esdf.spec().VoxelOf(p), astar));
    const bool on = DistanceToSegment(p, route.front(), route.back()) < 1e-9;
    off_route += !on;
    // Points off the route are those of the detour, near the pillar only.
    if (!on) {
      EXPECT_LT(std::abs(p.x() - 5.0), 1.5) << p.transpose();
    }
  }
  EXPECT_GT(off_route, 5);
  EXPECT_NEAR(s.arc_m.back(), route.length_m(), 1e-9);
}

TEST(RouteGuideTest, ARouteWhoseEndIsBlockedFailsWithASentence) {
  const Esdf esdf = World(true);
  AStarOptions astar;
  AStarSearch search(esdf, astar);
  const Route route({{1, 2, 1}, {5, 2, 1}});  // Ends inside the pillar.
  RouteGuideSummary s;
  const GuidePath guide = MakeRouteGuide(&search, esdf, route, route.front(), 0.0, astar, {}, &s);
  EXPECT_FALSE(s.ok());
  EXPECT_TRUE(guide.points.empty());
  EXPECT_NE(s.astar.message.find("the route is blocked from"), std::string::npos)
      << s.astar.message;
}

TEST(RouteGuideTest, TheSpacingFollowsTheTurnRadius) {
  // A circle of radius R: the reference speed is sqrt(a R) (below the
  // nominal speed), so the spacing dt sqrt(a R); straight: the nominal.
  RouteGuideOptions o;
  o.spacing_m = 0.1;
  o.dt_s = 0.05;
  o.lateral_acceleration_mps2 = 0.75;
  for (double radius : {0.5, 1.0, 2.0}) {
    std::vector<Eigen::Vector3d> circle;
    for (int i = 0; i <= 2000; ++i) {
      const double t = 2.0 * M_PI * i / 2000.0;
      circle.emplace_back(radius * std::cos(t), radius * std::sin(t), 1.0);
    }
    const Route route(circle);
    const double expected = o.dt_s * std::min(2.0, std::sqrt(o.lateral_acceleration_mps2 * radius));
    // The circle through points a quarter metre apart along it is the circle
    // (up to the polygon's chords: 1e-4 of the radius with 2000 sides).
    EXPECT_NEAR(RouteSpacing(route, 0.5 * route.length_m(), o), expected, 1e-3 * expected);
  }
  const Route straight({{0, 0, 0}, {10, 0, 0}});
  EXPECT_DOUBLE_EQ(RouteSpacing(straight, 5.0, o), o.spacing_m);
  o.lateral_acceleration_mps2 = 0.0;
  EXPECT_DOUBLE_EQ(RouteSpacing(straight, 5.0, o), o.spacing_m);
}

}  // namespace
}  // namespace eva
