// OccupancyGrid: a binary voxel map of obstacles (1 = occupied, 0 = free).
//
// A value type holding a GridSpec and one byte per voxel. Unknown space does
// not exist at this layer: whatever is not marked occupied is free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "eva/map/grid_spec.h"

namespace eva {

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  // All voxels free.
  explicit OccupancyGrid(const GridSpec& spec);

  const GridSpec& spec() const { return spec_; }
  const std::vector<uint8_t>& cells() const { return cells_; }

  bool IsOccupied(int64_t index) const { return cells_[index] != 0; }
  bool IsOccupied(const Eigen::Vector3i& v) const { return cells_[spec_.Index(v)] != 0; }
  void SetOccupied(int64_t index, bool occupied = true) { cells_[index] = occupied ? 1 : 0; }
  void SetOccupied(const Eigen::Vector3i& v, bool occupied = true) {
    SetOccupied(spec_.Index(v), occupied);
  }

  int64_t CountOccupied() const;
  // Every voxel occupied, or every voxel free.
  void Fill(bool occupied);
  // Moves the grid by `offset` voxels (its origin by offset x resolution, a
  // window moving over the world): a voxel in both the old and the new grid
  // keeps its cell, the voxels entering are set to `entering`.
  void Shift(const Eigen::Vector3i& offset, bool entering = false);

  // Marks every free voxel whose centre lies within radius_m (inclusive) of an
  // occupied voxel's centre: an exact Euclidean (spherical) dilation, by
  // stamping the ball around each occupied voxel where the obstacles are
  // sparse for the radius, else with the distance transform (the same
  // voxels either way). A radius below one voxel changes nothing.
  // Returns the number of voxels newly marked.
  int64_t Inflate(double radius_m);

  // Marks as occupied every free voxel that cannot be reached from the grid's
  // border through free voxels (6-connected): the inside of closed surfaces.
  // Returns the number of voxels filled.
  int64_t FillEnclosedSpace();

 private:
  GridSpec spec_;
  std::vector<uint8_t> cells_;
};

// The offsets (in voxels, the centre's excluded) of the voxels whose centres
// lie within radius_m of a voxel's centre on a lattice of resolution_m: what
// an inflation by radius_m stamps around each occupied voxel. Empty below one
// voxel.
std::vector<Eigen::Vector3i> InflationBall(double radius_m, double resolution_m);

}  // namespace eva
