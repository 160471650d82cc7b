#include "eva/map/sparse_occupancy.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <unordered_set>

#include "eva/common/error.h"

namespace eva {

SparseOccupancy::SparseOccupancy(const GridSpec& spec) : spec_(spec) {
  if ((spec.dims.cast<int64_t>().array() > kMaxDims).any() || (spec.dims.array() < 0).any()) {
    throw Error("a map of " + spec.DimsString() + " voxels: more than " + std::to_string(kMaxDims) +
                " voxels along an axis, beyond what its blocks index");
  }
}

SparseOccupancy SparseOccupancy::FromGrid(const OccupancyGrid& grid) {
  SparseOccupancy sparse(grid.spec());
  const GridSpec& s = grid.spec();
  const std::vector<uint8_t>& cells = grid.cells();
  int64_t index = 0;
  for (int k = 0; k < s.dims.z(); ++k) {
    for (int j = 0; j < s.dims.y(); ++j) {
      for (int i = 0; i < s.dims.x(); ++i, ++index) {
        if (cells[static_cast<size_t>(index)] != 0) sparse.Set({i, j, k});
      }
    }
  }
  return sparse;
}

void SparseOccupancy::Set(const Eigen::Vector3i& v) {
  if (!Inside(v)) throw Error("sparse map: a voxel set outside the map");
  const int bit = Bit(v);
  blocks_[Key(v / kBlockEdge)][static_cast<size_t>(bit / 64)] |= uint64_t{1} << (bit % 64);
}

bool SparseOccupancy::IsOccupied(const Eigen::Vector3i& v) const {
  if (!Inside(v)) return false;
  const auto it = blocks_.find(Key(v / kBlockEdge));
  if (it == blocks_.end()) return false;
  const int bit = Bit(v);
  return (it->second[static_cast<size_t>(bit / 64)] >> (bit % 64)) & 1;
}

int64_t SparseOccupancy::CountOccupied() const {
  int64_t n = 0;
  for (const auto& [key, block] : blocks_) {
    for (uint64_t word : block) n += __builtin_popcountll(word);
  }
  return n;
}

std::optional<int64_t> SparseOccupancy::Inflate(double radius_m, int64_t max_blocks) {
  const std::vector<Eigen::Vector3i> ball = InflationBall(radius_m, spec_.resolution_m);
  if (ball.empty()) return 0;
  int reach = 0;  // Voxels.
  for (const Eigen::Vector3i& o : ball) reach = std::max(reach, o.maxCoeff());
  const int block_reach = (reach + kBlockEdge - 1) / kBlockEdge;
  const Eigen::Vector3i last_block = (spec_.dims - Eigen::Vector3i::Ones()) / kBlockEdge;
  std::unordered_set<uint64_t> reached;
  for (const auto& [key, block] : blocks_) {
    const Eigen::Vector3i b = BlockOfKey(key);
    const Eigen::Vector3i lo = (b - Eigen::Vector3i::Constant(block_reach)).cwiseMax(0);
    const Eigen::Vector3i hi = (b + Eigen::Vector3i::Constant(block_reach)).cwiseMin(last_block);
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          reached.insert(Key({x, y, z}));
          if (static_cast<int64_t>(reached.size()) > max_blocks) return std::nullopt;
        }
  }
  const int64_t before = CountOccupied();
  const SparseOccupancy source = *this;
  source.ForEachOccupied(Eigen::Vector3i::Zero(), spec_.dims, [&](const Eigen::Vector3i& v) {
    for (const Eigen::Vector3i& o : ball) {
      if (Inside(v + o)) Set(v + o);
    }
  });
  return CountOccupied() - before;
}

double SparseOccupancy::BlockBytes(int64_t blocks) {
  // The block, and the hash map's node (key, pointer) and bucket.
  return static_cast<double>(blocks) * (sizeof(Block) + 3 * sizeof(void*) + sizeof(uint64_t));
}

std::string BlocksOverBudget(int64_t blocks, double budget_bytes) {
  std::ostringstream msg;
  msg.precision(3);
  msg << blocks << " blocks of " << SparseOccupancy::kBlockEdge << "^3 voxels ("
      << SparseOccupancy::BlockBytes(blocks) / 1e9 << " GB), over the memory budget of "
      << budget_bytes / 1e9 << " GB (raise it with --max-memory-gb or coarsen --resolution)";
  return msg.str();
}

double SparseOccupancy::bytes() const { return BlockBytes(blocks()); }

Eigen::Vector3i SparseOccupancy::OffsetOf(const GridSpec& other) const {
  const double res = spec_.resolution_m;
  const Eigen::Vector3d voxels = (other.origin_m - spec_.origin_m) / res;
  const Eigen::Vector3d rounded = voxels.array().round().matrix();
  if (std::abs(other.resolution_m - res) > 1e-12 * res ||
      (voxels - rounded).cwiseAbs().maxCoeff() > 1e-6 ||
      rounded.cwiseAbs().maxCoeff() > static_cast<double>(kMaxDims)) {
    throw Error("a grid not on the map's lattice (its resolution or origin is off)");
  }
  return rounded.cast<int>();
}

void SparseOccupancy::CopyInto(OccupancyGrid* grid) const {
  grid->Fill(false);
  CopyBoxInto(grid, Eigen::Vector3i::Zero(), grid->spec().dims);
}

void SparseOccupancy::CopyBoxInto(OccupancyGrid* grid, const Eigen::Vector3i& lo,
                                  const Eigen::Vector3i& hi) const {
  const Eigen::Vector3i offset = OffsetOf(grid->spec());
  ForEachOccupied(lo + offset, hi + offset,
                  [&](const Eigen::Vector3i& v) { grid->SetOccupied(v - offset); });
}

}  // namespace eva
