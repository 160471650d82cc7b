// ObstacleDistanceIndex: exact distances from a point to the occupied voxel
// centres of a grid, in a quadratic norm |x|_Q = sqrt(x^T Q x) and in the
// Euclidean norm, as SDDM needs them (d_Q from the governor to the
// obstacles).
//
// The occupied centres are bucketed in cubic cells of cell_size_m. A query
// visits cells in rings of growing Chebyshev distance around the point's
// cell. It skips a cell whose points' bounding box B cannot beat the best
// found so far in either norm: in Q, with Q = sum_i lambda_i u_i u_i^T, no
// x in B (relative to the point) has |x|_Q^2 below sum_i lambda_i (min over
// B of |u_i . x|)^2, a bound that follows the anisotropy of Q. It stops once
// a ring's nearest possible point is farther in both norms: with q_min the
// smallest eigenvalue of Q, |x|_Q >= sqrt(q_min) |x|, so every obstacle
// closer in Q than the best so far has been seen. The result is the minimum
// over all occupied centres (the test checks it against brute force).
// Obstacles farther than max_range_m (Euclidean) are not looked for: when
// none is nearer, the result is sqrt(q_min) max_range_m for Q and
// max_range_m for the Euclidean norm, lower bounds of the true distances (on
// the safe side).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "eva/map/occupancy_grid.h"

namespace eva {

struct ObstacleDistance {
  double q_distance_m = 0.0;          // min |p - o|_Q over occupied centres o.
  double euclidean_distance_m = 0.0;  // min |p - o|.
  bool found = false;                 // An obstacle within max_range_m.
  int points_checked = 0;
};

class ObstacleDistanceIndex {
 public:
  explicit ObstacleDistanceIndex(double cell_size_m = 0.5);

  // Re-reads the occupied voxels of `grid`.
  void Rebuild(const OccupancyGrid& grid);
  // After `grid` (the one indexed last) changed: adds its newly occupied
  // voxels, at the cost of comparing its cells with those indexed; rebuilds
  // when a voxel was freed or the grid is another one. Queries then give
  // what they give after Rebuild (minima do not depend on the order of the
  // points in a cell).
  void Update(const OccupancyGrid& grid);
  // Q symmetric positive definite with smallest eigenvalue q_min > 0.
  ObstacleDistance Query(const Eigen::Vector3d& p_m, const Eigen::Matrix3d& q, double q_min,
                         double max_range_m) const;
  // Query with Q the identity: the Euclidean distance alone (q_distance_m
  // equals it), without the work for another norm; the same minimum.
  ObstacleDistance EuclideanQuery(const Eigen::Vector3d& p_m, double max_range_m) const;
  int64_t size() const { return points_; }

 private:
  double cell_size_m_;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Zero();  // Cells along x, y, z.
  struct Cell {
    std::vector<float> x, y, z;  // Occupied centres (m), by coordinate.
    Eigen::Vector3f lo, hi;      // Their bounding box, when there are any,
    Eigen::Vector3d lo_m, hi_m;  // and that box grown by a micrometre (m).
  };
  std::vector<Cell> cells_;
  std::vector<uint8_t> filled_;   // Per cell: 1 if it holds points (read first, a byte per cell).
  GridSpec indexed_spec_;         // The grid last indexed (its origin is the cells').
  std::vector<uint8_t> indexed_;  // Its cells as last indexed.
  int64_t points_ = 0;
  void Add(const GridSpec& spec, int64_t voxel);
  template <bool kWithQ>
  ObstacleDistance Search(const Eigen::Vector3d& p_m, const Eigen::Matrix3d& q, double q_min,
                          double max_range_m) const;
};

}  // namespace eva
