// A random occupancy grid, for the tests of the map layer and those above it.
#pragma once

#include <Eigen/Core>
#include <random>

#include "eva/map/occupancy_grid.h"

namespace eva::test {

// A grid with each voxel occupied with probability `fill`.
inline OccupancyGrid RandomGrid(const Eigen::Vector3i& dims, double resolution, double fill,
                                uint32_t seed) {
  GridSpec spec;
  spec.origin_m = Eigen::Vector3d(-1.0, 2.0, 0.5);
  spec.resolution_m = resolution;
  spec.dims = dims;
  OccupancyGrid grid(spec);
  std::mt19937 rng(seed);
  std::bernoulli_distribution occupied(fill);
  for (int64_t i = 0; i < spec.NumVoxels(); ++i) grid.SetOccupied(i, occupied(rng));
  return grid;
}

}  // namespace eva::test
