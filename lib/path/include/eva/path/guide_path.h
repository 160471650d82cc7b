// Guide points from an A* voxel path: line-of-sight shortening, then uniform
// resampling (paper Sec. IV-C: "g_i is the i-th uniformly distributed point of
// the guiding path").
//
// Shortening: from the first vertex, the path jumps to the last later vertex
// still visible from it, where a segment is visible when every voxel it
// passes through is one A* may enter. The first and last
// vertices are the exact start and goal points, not their voxel centres.
// Resampling: points at equal arc-length spacing along the whole shortened
// polyline, the spacing being the largest not above `spacing_m` that divides
// its length; the first point is the start and the last the goal, exactly, and
// no two consecutive points coincide (the original code repeated every corner).
// The spacing ties the guide to the MPC: spacing = reference speed x step.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "eva/map/esdf.h"
#include "eva/path/astar.h"

namespace eva {

struct GuidePathOptions {
  double spacing_m = 0.1;  // Default: 2 m/s x 0.05 s, the original's spacing.
  // The released code's guide points instead (notes on it, 5 step 3): each
  // segment of the shortened polyline resampled on its own, in
  // round(length / spacing) equal steps, and every vertex after the start
  // emitted twice (the reference pauses for a step there).
  bool repeat_vertices = false;
};

struct GuidePath {
  std::vector<Eigen::Vector3d> vertices;  // The shortened polyline, start to goal.
  std::vector<Eigen::Vector3d> points;    // The guide points g_0 .. g_M.
  double length_m = 0.0;                  // Of the shortened polyline.
};

// True when every voxel the segment passes through is one A* may enter.
bool SegmentIsTraversable(const Esdf& esdf, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const AStarOptions& options);

// Points at equal arc length along the polyline `vertices`, the spacing
// being the largest not above `spacing_m` that divides its length; the first
// and last points are the first and last vertices, exactly (one point when
// the polyline has no length). Throws eva::Error for a spacing that is not
// positive or no vertex.
std::vector<Eigen::Vector3d> ResamplePolyline(const std::vector<Eigen::Vector3d>& vertices,
                                              double spacing_m);

// `cells` is an A* path (at least one voxel); `start_m` and `goal_m` lie in
// its first and last voxels. Throws eva::Error for a spacing that is not
// positive.
GuidePath MakeGuidePath(const Esdf& esdf, const std::vector<Eigen::Vector3i>& cells,
                        const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                        const AStarOptions& astar, const GuidePathOptions& options);

}  // namespace eva
