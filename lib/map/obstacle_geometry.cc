#include "eva/map/obstacle_geometry.h"

#include <algorithm>
#include <cmath>

#include "triangle_box_overlap.h"

namespace eva {

Eigen::AlignedBox3d ObstacleGeometry::Bounds() const {
  Eigen::AlignedBox3d box;  // Empty.
  for (const auto& p : points) box.extend(p);
  for (const auto& b : boxes) box.extend(b);
  for (const auto& t : triangles) {
    box.extend(t.a);
    box.extend(t.b);
    box.extend(t.c);
  }
  return box;
}

namespace {

// Voxel index range [lo, hi] (inclusive) whose centres may lie in or whose
// cubes may touch [min_m, max_m], clipped to the grid. Empty when lo > hi.
void VoxelRange(const GridSpec& spec, const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m,
                Eigen::Vector3i* lo, Eigen::Vector3i* hi) {
  *lo = spec.VoxelOf(min_m).cwiseMax(0);
  *hi = spec.VoxelOf(max_m).cwiseMin(spec.dims - Eigen::Vector3i::Ones());
}

// The rasterization onto `spec`, marking each voxel with mark(v).
template <typename Mark>
RasterizeSummary RasterizeWith(const ObstacleGeometry& obstacles, const GridSpec& spec,
                               Mark&& mark) {
  RasterizeSummary summary;
  for (const auto& p : obstacles.points) {
    if (!RasterizePoint(p, spec, mark)) ++summary.points_outside;
  }
  for (const auto& box : obstacles.boxes) {
    // Centres c with min <= c < max: indices ceil((min - o)/r - 1/2) .. .
    Eigen::Vector3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      const double umin = (box.min()[a] - spec.origin_m[a]) / spec.resolution_m - 0.5;
      const double umax = (box.max()[a] - spec.origin_m[a]) / spec.resolution_m - 0.5;
      lo[a] = std::max(0, static_cast<int>(std::ceil(std::clamp(umin, -1e9, 1e9))));
      hi[a] =
          std::min(spec.dims[a] - 1, static_cast<int>(std::ceil(std::clamp(umax, -1e9, 1e9))) - 1);
    }
    if ((lo.array() > hi.array()).any()) {
      ++summary.boxes_outside;
      continue;
    }
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i) mark(Eigen::Vector3i(i, j, k));
  }
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * spec.resolution_m);
  for (const auto& t : obstacles.triangles) {
    const Eigen::Vector3d tmin = t.a.cwiseMin(t.b).cwiseMin(t.c);
    const Eigen::Vector3d tmax = t.a.cwiseMax(t.b).cwiseMax(t.c);
    // Widen by a hair so that a vertex exactly on a voxel face tests both sides.
    const Eigen::Vector3d eps = Eigen::Vector3d::Constant(1e-9 * spec.resolution_m);
    Eigen::Vector3i lo, hi;
    VoxelRange(spec, tmin - eps, tmax + eps, &lo, &hi);
    bool touched = false;
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i) {
          const Eigen::Vector3i v(i, j, k);
          if (internal::TriangleOverlapsBox(spec.Centre(v), half, t.a, t.b, t.c)) {
            mark(v);
            touched = true;
          }
        }
    if (!touched) ++summary.triangles_outside;
  }
  return summary;
}

}  // namespace

RasterizeSummary Rasterize(const ObstacleGeometry& obstacles, OccupancyGrid* grid) {
  return RasterizeWith(obstacles, grid->spec(),
                       [grid](const Eigen::Vector3i& v) { grid->SetOccupied(v); });
}

RasterizeSummary Rasterize(const ObstacleGeometry& obstacles, SparseOccupancy* map) {
  return RasterizeWith(obstacles, map->spec(), [map](const Eigen::Vector3i& v) { map->Set(v); });
}

RasterizeSummary Rasterize(const ObstacleGeometry& obstacles, const GridSpec& spec,
                           const std::function<void(const Eigen::Vector3i&)>& mark) {
  return RasterizeWith(obstacles, spec, mark);
}

}  // namespace eva
