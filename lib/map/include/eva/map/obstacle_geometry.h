// ObstacleGeometry: obstacles as the map files describe them, before they are
// turned into voxels: points (point clouds), solid axis-aligned boxes (OctoMap
// leaves) and triangles (mesh surfaces), all in the world frame in metres.
//
// Rasterize marks the voxels of a grid that the obstacles occupy:
//   points:    the voxel containing the point;
//   boxes:     every voxel whose centre lies in the box (half-open [min, max));
//   triangles: every voxel whose closed cube overlaps the triangle, decided
//              exactly by the separating-axis test (triangle_box_overlap.h),
//              not by sampling the surface.
// Obstacles outside the grid are dropped and counted in the summary.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "eva/map/occupancy_grid.h"
#include "eva/map/sparse_occupancy.h"

namespace eva {

struct Triangle {
  Eigen::Vector3d a, b, c;
};

struct ObstacleGeometry {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::AlignedBox3d> boxes;
  std::vector<Triangle> triangles;

  bool Empty() const { return points.empty() && boxes.empty() && triangles.empty(); }
  // The smallest box holding every obstacle (empty box when there are none).
  Eigen::AlignedBox3d Bounds() const;
};

struct RasterizeSummary {
  int64_t points_outside = 0;     // Points that fell outside the grid.
  int64_t boxes_outside = 0;      // Boxes that marked no voxel of the grid.
  int64_t triangles_outside = 0;  // Triangles that touch no voxel of the grid.
};

RasterizeSummary Rasterize(const ObstacleGeometry& obstacles, OccupancyGrid* grid);
// The same voxels, into a sparse map (sparse_occupancy.h).
RasterizeSummary Rasterize(const ObstacleGeometry& obstacles, SparseOccupancy* map);
// The same voxels of `spec`, each passed to mark(v) (once or more).
RasterizeSummary Rasterize(const ObstacleGeometry& obstacles, const GridSpec& spec,
                           const std::function<void(const Eigen::Vector3i&)>& mark);
// One point: marks its voxel and returns true, or false when it lies outside
// the grid (points streamed from a file rather than held).
template <typename Mark>
bool RasterizePoint(const Eigen::Vector3d& p, const GridSpec& spec, Mark&& mark) {
  const Eigen::Vector3i v = spec.VoxelOf(p);
  if (!spec.Contains(v)) return false;
  mark(v);
  return true;
}

}  // namespace eva
