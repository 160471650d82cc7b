#include "triangle_box_overlap.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace eva::internal {
namespace {

// True when the projections of the triangle (vertices v0..v2, relative to the
// box centre) and of the box onto `axis` are disjoint.
bool Separates(const Eigen::Vector3d& axis, const Eigen::Vector3d& v0, const Eigen::Vector3d& v1,
               const Eigen::Vector3d& v2, const Eigen::Vector3d& half) {
  const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
  const double r =
      half.x() * std::abs(axis.x()) + half.y() * std::abs(axis.y()) + half.z() * std::abs(axis.z());
  // A tiny relative tolerance keeps touching contacts overlapping despite
  // rounding (e.g. a face lying exactly on a voxel face).
  const double tol = 1e-12 * (r + std::abs(p0) + std::abs(p1) + std::abs(p2));
  return std::min({p0, p1, p2}) > r + tol || std::max({p0, p1, p2}) < -r - tol;
}

}  // namespace

bool TriangleOverlapsBox(const Eigen::Vector3d& box_centre, const Eigen::Vector3d& half,
                         const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c) {
  const Eigen::Vector3d v0 = a - box_centre, v1 = b - box_centre, v2 = c - box_centre;
  // Box normals: the triangle's bounding box against the box.
  for (int i = 0; i < 3; ++i) {
    if (Separates(Eigen::Vector3d::Unit(i), v0, v1, v2, half)) return false;
  }
  const Eigen::Vector3d e[3] = {v1 - v0, v2 - v1, v0 - v2};
  // Triangle normal.
  const Eigen::Vector3d normal = e[0].cross(e[1]);
  if (normal.squaredNorm() > 0.0 && Separates(normal, v0, v1, v2, half)) return false;
  // Edge cross products (a zero axis separates nothing and is skipped).
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d axis = Eigen::Vector3d::Unit(i).cross(e[j]);
      if (axis.squaredNorm() > 0.0 && Separates(axis, v0, v1, v2, half)) return false;
    }
  }
  return true;
}

}  // namespace eva::internal
