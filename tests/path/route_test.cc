// Route: arc lengths, slicing, the bounded nearest-point search and the
// coverage distance, against closed forms and brute force.
#include "eva/path/route.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eva/common/error.h"

namespace eva {
namespace {

// A figure-eight (lemniscate of Gerono) sampled densely: it crosses itself
// at the origin, at arc lengths a quarter and three quarters of the way.
std::vector<Eigen::Vector3d> FigureEight(int n) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= n; ++i) {
    const double t = 2.0 * M_PI * i / n;
    p.emplace_back(2.0 * std::sin(t), 2.0 * std::sin(t) * std::cos(t), 1.0);
  }
  return p;
}

TEST(RouteTest, MergesNearPointsAndKeepsTheArcLengthOfEveryInput) {
  // 0 -> 1 m along x, with a hover (repeated points) in the middle.
  std::vector<Eigen::Vector3d> in = {
      {0, 0, 1}, {0.5, 0, 1}, {0.5004, 0, 1}, {0.5, 0.0003, 1}, {1, 0, 1}};
  const Route r(in);
  EXPECT_EQ(r.points().size(), 3u);
  EXPECT_NEAR(r.length_m(), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.InputArcLength(0), 0.0);
  EXPECT_DOUBLE_EQ(r.InputArcLength(2), 0.5);  // Merged into the point at 0.5.
  EXPECT_NEAR(r.InputArcLength(4), 1.0, 1e-12);
  EXPECT_TRUE(r.At(0.25).isApprox(Eigen::Vector3d(0.25, 0, 1)));
  EXPECT_TRUE(r.At(-1.0).isApprox(r.front()));
  EXPECT_TRUE(r.At(9.0).isApprox(r.back()));
}

TEST(RouteTest, RefusesRoutesWithoutTwoDistinctPoints) {
  EXPECT_THROW(Route({{1, 2, 3}}), Error);
  EXPECT_THROW(Route({{1, 2, 3}, {1, 2, 3.001}}), Error);
  EXPECT_THROW(Route({{1, 2, 3}, {std::nan(""), 2, 3}}), Error);
}

TEST(RouteTest, SliceHoldsTheRouteBetweenItsEnds) {
  const Route r({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
  const auto s = r.Slice(0.5, 2.5);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_TRUE(s[0].isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(s[1].isApprox(Eigen::Vector3d(1, 0, 0)));
  EXPECT_TRUE(s[2].isApprox(Eigen::Vector3d(1, 1, 0)));
  EXPECT_TRUE(s[3].isApprox(Eigen::Vector3d(0.5, 1, 0)));
  EXPECT_EQ(r.Slice(1.5, 1.5).size(), 1u);
}

TEST(RouteTest, ProjectionSearchesOnlyForwardWithinItsInterval) {
  const Route r(FigureEight(4000));
  const double length = r.length_m();
  const Eigen::Vector3d crossing(0, 0, 1);
  // Unbounded, the crossing is nearest at its first passage (ties: the
  // smallest arc length)...
  EXPECT_NEAR(r.Project(crossing, 0.0, length), 0.0, 1e-9);
  // ...from a quarter of the way on, at its second passage (the middle of the
  // route), never at the third...
  EXPECT_NEAR(r.Project(crossing, 0.3 * length, length), 0.5 * length, 1e-3);
  // ...and within an interval that ends before it, at the interval's end.
  EXPECT_NEAR(r.Project(crossing, 0.3 * length, 0.4 * length), 0.4 * length, 0.05 * length);
  // Brute force over the vertices: the projection is at least as near.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d p(u(rng), u(rng), 1.0 + 0.2 * u(rng));
    const double from = 0.5 * length * (u(rng) + 2.5) / 5.0, to = from + 0.4 * length;
    const double s = r.Project(p, from, to);
    ASSERT_GE(s, from - 1e-12);
    ASSERT_LE(s, to + 1e-12);
    double best = 1e300;
    for (double a = from; a <= to; a += 1e-3) best = std::min(best, (r.At(a) - p).norm());
    EXPECT_LE((r.At(s) - p).norm(), best + 1e-9);
  }
}

TEST(RouteTest, FarthestDistanceMatchesBruteForce) {
  std::mt19937 rng(7);
  std::normal_distribution<double> step(0.0, 0.3);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Eigen::Vector3d> path = {Eigen::Vector3d::Zero()}, points;
    for (int i = 0; i < 400; ++i)
      path.push_back(path.back() + Eigen::Vector3d(step(rng), step(rng), step(rng)));
    for (int i = 0; i < 300; ++i) {
      // Near the path, and a few far from it (the search's fallback).
      const Eigen::Vector3d offset(step(rng), step(rng), step(rng));
      points.push_back(path[(i * 7) % path.size()] + (i % 50 == 0 ? 30.0 : 3.0) * offset);
    }
    double brute = 0.0;
    for (const auto& p : points) {
      double best = 1e300;
      for (size_t i = 0; i + 1 < path.size(); ++i) {
        const Eigen::Vector3d d = path[i + 1] - path[i];
        const double t = std::clamp((p - path[i]).dot(d) / d.squaredNorm(), 0.0, 1.0);
        best = std::min(best, (path[i] + t * d - p).norm());
      }
      brute = std::max(brute, best);
    }
    EXPECT_NEAR(FarthestDistance(points, path), brute, 1e-12);
  }
  EXPECT_EQ(FarthestDistance({}, {{0, 0, 0}}), 0.0);
  EXPECT_NEAR(FarthestDistance({{3, 4, 0}}, {{0, 0, 0}}), 5.0, 1e-12);
}

}  // namespace
}  // namespace eva
