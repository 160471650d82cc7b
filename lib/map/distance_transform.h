// Exact squared Euclidean distance transform (Felzenszwalb & Huttenlocher,
// "Distance Transforms of Sampled Functions", ToC 2012), internal to the map
// layer.
//
// For a box of voxels [lo, hi) of a grid, computes for every voxel v of the box
// the squared distance, in voxel units, from its centre to the nearest centre
// of a seed voxel inside the same box: min over seeds s of |v - s|^2. Seeds are
// the voxels whose occupancy byte equals `seed_value`. Voxels with no seed in
// the box get kNoSeed. The result is exact: squared distances are integers,
// represented exactly while they stay below 2^24 (boxes up to 2000 voxels
// along their diagonal).
//
// Separable: a linear scan along x, then the lower envelope of parabolas along
// y and along z; each line is O(n). Lines along y and z are gathered in
// blocks of 16 neighbouring x so that memory is read a cache line at a time.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "eva/map/grid_spec.h"

namespace eva::internal {

inline constexpr float kNoSeed = std::numeric_limits<float>::infinity();

// `occupancy` holds spec.NumVoxels() bytes. `squared_distance` is resized to
// the box's voxel count and laid out x fastest over the box.
void SquaredDistanceTransform(const GridSpec& spec, const uint8_t* occupancy, uint8_t seed_value,
                              const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                              std::vector<float>* squared_distance);

}  // namespace eva::internal
