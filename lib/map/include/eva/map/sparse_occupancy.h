// SparseOccupancy: the voxels of a GridSpec that obstacles occupy, stored in
// blocks of 16 x 16 x 16 voxels (one bit each, 512 bytes a block) in a hash
// map, allocated only where an obstacle lies: a map of a 3 km route costs its
// obstacles, not its bounding box. Voxels are indexed as in the spec (i, j, k
// from its origin); voxels outside the spec's box, any of them, are free.
//
// A value type. Not thread-safe for writes; reads may run concurrently.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "eva/map/grid_spec.h"
#include "eva/map/occupancy_grid.h"

namespace eva {

class SparseOccupancy {
 public:
  static constexpr int kBlockEdge = 16;  // Voxels along each side of a block.
  static constexpr int kBlockVoxels = kBlockEdge * kBlockEdge * kBlockEdge;
  // Voxels along each axis a spec may have (block coordinates of 20 bits).
  static constexpr int64_t kMaxDims = int64_t{kBlockEdge} << 20;

  SparseOccupancy() = default;
  // All voxels free. Throws eva::Error when the spec has more than kMaxDims
  // voxels along an axis (their blocks would not have distinct keys).
  explicit SparseOccupancy(const GridSpec& spec);
  // The occupied voxels of `grid`, on its spec.
  static SparseOccupancy FromGrid(const OccupancyGrid& grid);

  const GridSpec& spec() const { return spec_; }
  // Marks voxel v (which must lie in the spec's box) occupied.
  void Set(const Eigen::Vector3i& v);
  bool IsOccupied(const Eigen::Vector3i& v) const;
  int64_t CountOccupied() const;
  // OccupancyGrid::Inflate's dilation (the same voxels, inside the spec),
  // stamping InflationBall around each occupied voxel. Returns the number of
  // voxels newly marked; or, leaving the map as it is, none when the result
  // could need more than max_blocks blocks (the blocks within the radius of
  // an occupied one, counted first: a resolution too fine for the radius is
  // refused at once, not after minutes of stamping).
  std::optional<int64_t> Inflate(double radius_m,
                                 int64_t max_blocks = std::numeric_limits<int64_t>::max());
  int64_t blocks() const { return static_cast<int64_t>(blocks_.size()); }
  // Memory the blocks take, with the hash map's share (bytes).
  double bytes() const;
  // Memory `blocks` blocks take (bytes): what a budget is checked against.
  static double BlockBytes(int64_t blocks);

  // Calls visit(v) for every occupied voxel v with lo <= v < hi (voxel
  // indices of the spec; the box may reach beyond it), block by block.
  template <typename Visit>
  void ForEachOccupied(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, Visit&& visit) const;
  // Calls visit(v) for every voxel with lo <= v < hi occupied here and not
  // in `mask` (a map on the same spec), and marks in `mask` those for which
  // it returns true: a set of the obstacles seen, checked and grown a block
  // at a time with bit operations.
  template <typename Visit>
  void ForEachOccupiedNotIn(SparseOccupancy* mask, const Eigen::Vector3i& lo,
                            const Eigen::Vector3i& hi, Visit&& visit) const;
  // The occupancy of `grid`'s voxels, whose spec must lie on this one's
  // lattice (the same resolution, its origin a whole number of voxels away):
  // each voxel of `grid` set to this map's voxel there.
  void CopyInto(OccupancyGrid* grid) const;
  // The same for the box [lo, hi) of `grid`'s voxels only, marking its
  // occupied ones (the others are left as they are).
  void CopyBoxInto(OccupancyGrid* grid, const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) const;
  // Where `other` (a spec on this one's lattice) has voxel (0, 0, 0), in
  // this spec's voxel indices. Throws eva::Error when it is not on the lattice.
  Eigen::Vector3i OffsetOf(const GridSpec& other) const;

 private:
  using Block = std::array<uint64_t, kBlockVoxels / 64>;
  static uint64_t Key(const Eigen::Vector3i& block) {
    return (static_cast<uint64_t>(block.x()) << 40) | (static_cast<uint64_t>(block.y()) << 20) |
           static_cast<uint64_t>(block.z());
  }
  static Eigen::Vector3i BlockOfKey(uint64_t key) {
    constexpr uint64_t kMask = (uint64_t{1} << 20) - 1;
    return Eigen::Vector3i(static_cast<int>(key >> 40), static_cast<int>((key >> 20) & kMask),
                           static_cast<int>(key & kMask));
  }
  static int Bit(const Eigen::Vector3i& v) {
    return (v.x() & (kBlockEdge - 1)) +
           kBlockEdge * ((v.y() & (kBlockEdge - 1)) + kBlockEdge * (v.z() & (kBlockEdge - 1)));
  }
  bool Inside(const Eigen::Vector3i& v) const { return spec_.Contains(v); }
  static Eigen::Vector3i VoxelOfBit(const Eigen::Vector3i& base, int bit) {
    return base + Eigen::Vector3i(bit % kBlockEdge, (bit / kBlockEdge) % kBlockEdge,
                                  bit / (kBlockEdge * kBlockEdge));
  }
  // Calls visit(key, base voxel, block) for every block overlapping [lo, hi).
  template <typename BlockVisit>
  void ForEachBlock(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi, BlockVisit&& visit) const;

  GridSpec spec_;
  std::unordered_map<uint64_t, Block> blocks_;
};

// "N blocks of 16^3 voxels (X GB), over the memory budget of Y GB (raise it
// with --max-memory-gb or coarsen --resolution)": the end of a sentence
// refusing a sparse map.
std::string BlocksOverBudget(int64_t blocks, double budget_bytes);

template <typename BlockVisit>
void SparseOccupancy::ForEachBlock(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                                   BlockVisit&& visit) const {
  if ((hi.array() <= lo.array()).any() || blocks_.empty()) return;
  const Eigen::Vector3i b_lo = lo / kBlockEdge, b_hi = (hi - Eigen::Vector3i::Ones()) / kBlockEdge;
  const Eigen::Array3d span = (b_hi - b_lo).cast<double>().array() + 1.0;
  if (span.prod() > static_cast<double>(blocks_.size())) {
    // Fewer blocks than the box has places: the blocks in it, in the order
    // the box's walk would visit them (z, then y, then x).
    std::vector<std::pair<Eigen::Vector3i, const Block*>> inside;
    for (const auto& [key, block] : blocks_) {
      const Eigen::Vector3i b = BlockOfKey(key);
      if ((b.array() >= b_lo.array()).all() && (b.array() <= b_hi.array()).all()) {
        inside.emplace_back(b, &block);
      }
    }
    std::sort(inside.begin(), inside.end(), [](const auto& a, const auto& b) {
      return std::make_tuple(a.first.z(), a.first.y(), a.first.x()) <
             std::make_tuple(b.first.z(), b.first.y(), b.first.x());
    });
    for (const auto& [b, block] : inside) visit(Key(b), b * kBlockEdge, *block);
    return;
  }
  for (int bz = b_lo.z(); bz <= b_hi.z(); ++bz) {
    for (int by = b_lo.y(); by <= b_hi.y(); ++by) {
      for (int bx = b_lo.x(); bx <= b_hi.x(); ++bx) {
        const uint64_t key = Key({bx, by, bz});
        const auto it = blocks_.find(key);
        if (it != blocks_.end()) visit(key, Eigen::Vector3i(bx, by, bz) * kBlockEdge, it->second);
      }
    }
  }
}

template <typename Visit>
void SparseOccupancy::ForEachOccupied(const Eigen::Vector3i& lo_in, const Eigen::Vector3i& hi_in,
                                      Visit&& visit) const {
  const Eigen::Vector3i lo = lo_in.cwiseMax(0), hi = hi_in.cwiseMin(spec_.dims);
  ForEachBlock(lo, hi, [&](uint64_t, const Eigen::Vector3i& base, const Block& block) {
    for (int w = 0; w < static_cast<int>(block.size()); ++w) {
      for (uint64_t bits = block[w]; bits != 0; bits &= bits - 1) {
        const Eigen::Vector3i v = VoxelOfBit(base, 64 * w + __builtin_ctzll(bits));
        if ((v.array() >= lo.array()).all() && (v.array() < hi.array()).all()) visit(v);
      }
    }
  });
}

template <typename Visit>
void SparseOccupancy::ForEachOccupiedNotIn(SparseOccupancy* mask, const Eigen::Vector3i& lo_in,
                                           const Eigen::Vector3i& hi_in, Visit&& visit) const {
  const Eigen::Vector3i lo = lo_in.cwiseMax(0), hi = hi_in.cwiseMin(spec_.dims);
  ForEachBlock(lo, hi, [&](uint64_t key, const Eigen::Vector3i& base, const Block& block) {
    const auto seen = mask->blocks_.find(key);
    const Block* done = seen == mask->blocks_.end() ? nullptr : &seen->second;
    Block* marks = nullptr;
    for (int w = 0; w < static_cast<int>(block.size()); ++w) {
      uint64_t bits = block[w] & ~(done != nullptr ? (*done)[w] : 0);
      for (; bits != 0; bits &= bits - 1) {
        const int bit = 64 * w + __builtin_ctzll(bits);
        const Eigen::Vector3i v = VoxelOfBit(base, bit);
        if ((v.array() < lo.array()).any() || (v.array() >= hi.array()).any()) continue;
        if (!visit(v)) continue;
        if (marks == nullptr) {
          marks = &mask->blocks_[key];
          done = marks;
        }
        (*marks)[static_cast<size_t>(w)] |= uint64_t{1} << (bit % 64);
      }
    }
  });
}

}  // namespace eva
