// Where a window's values can be compared with the whole map's: the voxels
// at least `pad` voxels from each of the window's x and y borders that is
// not also a border of the map (beyond it lies what the window does not
// hold).
#pragma once

#include <Eigen/Core>

namespace eva::test {

// `v`: a voxel of a window of `window_dims` whose voxel 0 is the map's
// voxel `at`, on a map of `map_dims`.
inline bool InWindowInterior(const Eigen::Vector3i& v, const Eigen::Vector3i& at,
                             const Eigen::Vector3i& window_dims, const Eigen::Vector3i& map_dims,
                             int pad) {
  for (int a = 0; a < 2; ++a) {
    if (at[a] > 0 && v[a] < pad) return false;
    if (at[a] + window_dims[a] < map_dims[a] && v[a] >= window_dims[a] - pad) return false;
  }
  return true;
}

}  // namespace eva::test
