#include "triangle_box_overlap.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <random>

namespace eva::internal {
namespace {

// Reference: the triangle and the box overlap iff some convex combination of
// the vertices lies in the box; checked by dense barycentric sampling plus the
// box's segments against the triangle (misses only grazing contacts, which the
// random cases below avoid by a margin).
bool SampledOverlap(const Eigen::Vector3d& c, const Eigen::Vector3d& h, const Eigen::Vector3d& a,
                    const Eigen::Vector3d& b, const Eigen::Vector3d& d) {
  const int n = 120;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const Eigen::Vector3d p = a + (b - a) * (double(i) / n) + (d - a) * (double(j) / n);
      if (((p - c).cwiseAbs().array() <= h.array()).all()) return true;
    }
  // Box edges through the triangle (triangle larger than the box).
  const Eigen::Vector3d normal = (b - a).cross(d - a);
  for (int e = 0; e < 12; ++e) {
    const int axis = e / 4;
    Eigen::Vector3d p0 = c, p1 = c;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    p0[u] = p1[u] = c[u] + ((e & 1) ? h[u] : -h[u]);
    p0[v] = p1[v] = c[v] + ((e & 2) ? h[v] : -h[v]);
    p0[axis] = c[axis] - h[axis];
    p1[axis] = c[axis] + h[axis];
    const double s0 = normal.dot(p0 - a), s1 = normal.dot(p1 - a);
    if (s0 * s1 > 0) continue;
    const Eigen::Vector3d x = p0 + (p1 - p0) * (s0 / (s0 - s1));
    const Eigen::Vector3d w0 = (b - a).cross(x - a), w1 = (d - b).cross(x - b),
                          w2 = (a - d).cross(x - d);
    if (w0.dot(normal) >= 0 && w1.dot(normal) >= 0 && w2.dot(normal) >= 0) return true;
  }
  return false;
}

TEST(TriangleBoxOverlapTest, AgreesWithSamplingOnRandomTriangles) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  const Eigen::Vector3d c(0, 0, 0), h(0.5, 0.5, 0.5);
  int overlaps = 0, checked = 0;
  for (int t = 0; t < 3000; ++t) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng)),
        d(u(rng), u(rng), u(rng));
    const bool exact = TriangleOverlapsBox(c, h, a, b, d);
    // Skip grazing cases where sampling is unreliable: compare with a box
    // shrunk and grown by 2 %.
    const bool inner = SampledOverlap(c, h * 0.98, a, b, d);
    const bool outer = SampledOverlap(c, h * 1.02, a, b, d);
    if (inner != outer) continue;
    ++checked;
    overlaps += exact;
    ASSERT_EQ(exact, inner) << a.transpose() << " | " << b.transpose() << " | " << d.transpose();
  }
  EXPECT_GT(checked, 2500);
  EXPECT_GT(overlaps, 300);
  EXPECT_LT(overlaps, checked - 300);
}

TEST(TriangleBoxOverlapTest, LargeTriangleThroughTheBoxWithNoVertexInside) {
  EXPECT_TRUE(TriangleOverlapsBox({0, 0, 0}, {0.05, 0.05, 0.05}, {-10, -10, 0.01}, {10, -10, 0.01},
                                  {0, 10, 0.01}));
  EXPECT_FALSE(TriangleOverlapsBox({0, 0, 0}, {0.05, 0.05, 0.05}, {-10, -10, 0.06}, {10, -10, 0.06},
                                   {0, 10, 0.06}));
  // A triangle touching the box's face counts as overlapping.
  EXPECT_TRUE(TriangleOverlapsBox({0, 0, 0}, {0.05, 0.05, 0.05}, {-1, -1, 0.05}, {1, -1, 0.05},
                                  {0, 1, 0.05}));
}

}  // namespace
}  // namespace eva::internal
