// Exact squared Euclidean distance transform of a binary grid (Felzenszwalb &
// Huttenlocher, "Distance Transforms of Sampled Functions", ToC 2012),
// internal to the map layer.
//
// For a box of voxels [lo, hi) of a grid, computes for every voxel v of the box
// the squared distance, in voxel units, from its centre to the centre of the
// nearest voxel of the other kind inside the same box: for a free voxel the
// nearest occupied one, for an occupied voxel the nearest free one. That is
// both halves of a signed field in one buffer: the distance to occupied voxels
// is 0 on occupied voxels and the distance to free voxels is 0 on free ones,
// so each voxel stores only the half that is not known to be 0, and every
// line is gathered once for both. Voxels with no voxel of the other kind in
// the box get kNoSeed.
//
// Exact integer arithmetic: the lower envelope of parabolas is built and read
// with cross-multiplied comparisons instead of floating-point intersection
// abscissae (which also keeps divisions off the critical path). Squared
// distances are stored as floats, exact while below 2^24 (boxes up to 2800
// voxels along the diagonal). Separable: linear scans along x, then the
// envelope along y and along z, in blocks of neighbouring x lines so that
// memory is read a cache line at a time. Along a line, each maximal run of
// voxels of one kind is transformed on its own (bounded by the two voxels of
// the other kind around it), so every voxel is visited once per axis.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <vector>

#include "eva/map/grid_spec.h"

namespace eva::internal {

inline constexpr float kNoSeed = std::numeric_limits<float>::infinity();

// `occupancy` holds spec.NumVoxels() bytes (0 free, non-zero occupied).
// `squared` is resized to the box's voxel count, laid out x fastest.
void SquaredDistanceToOtherKind(const GridSpec& spec, const uint8_t* occupancy,
                                const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                                std::vector<float>* squared);

// For every voxel of the box [lo, hi): the squared distance, in voxel units,
// from its centre to the nearest occupied voxel of the sub-box [seed_lo,
// seed_hi) (clipped to the box), or kNoSeed when that holds none; laid out
// as above. Used when obstacles are added in a small box: the first two 1-D
// passes only visit the lines through the sub-box (the axes are ordered to
// make them fewest), so for a sub-box much smaller than the box the cost is
// about one pass over the box instead of three.
void SquaredDistanceToOccupiedIn(const GridSpec& spec, const uint8_t* occupancy,
                                 const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                                 const Eigen::Vector3i& seed_lo, const Eigen::Vector3i& seed_hi,
                                 std::vector<float>* squared);

}  // namespace eva::internal
