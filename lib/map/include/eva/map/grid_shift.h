// Moving a grid's per-voxel values with the grid:
// a window that moves over the world by `offset` voxels keeps the values of
// the voxels it still covers.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace eva {

// `values` (x fastest, `dims`) of a grid whose origin moves by `offset`
// voxels: afterwards the value at v is the one that was at v + offset, or
// `fill` where v + offset was outside. In place, row by row (memmove), in
// the order that reads every row before it is overwritten.
template <typename T>
void ShiftValues(const Eigen::Vector3i& dims, const Eigen::Vector3i& offset, T fill,
                 std::vector<T>* values) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  if ((offset.cwiseAbs().array() >= dims.array()).any()) {
    std::fill(values->begin(), values->end(), fill);
    return;
  }
  T* data = values->data();
  const int x_from = std::max(0, -offset.x()), x_to = std::min(nx, nx - offset.x());
  const int64_t rows = static_cast<int64_t>(ny) * nz;
  const bool forward = offset.y() + static_cast<int64_t>(ny) * offset.z() >= 0;
  for (int64_t n = 0; n < rows; ++n) {
    const int64_t row = forward ? n : rows - 1 - n;
    const int j = static_cast<int>(row % ny), k = static_cast<int>(row / ny);
    T* out = data + row * nx;
    const int sj = j + offset.y(), sk = k + offset.z();
    if (sj < 0 || sj >= ny || sk < 0 || sk >= nz) {
      std::fill(out, out + nx, fill);
      continue;
    }
    const T* in = data + (static_cast<int64_t>(sk) * ny + sj) * nx;
    std::memmove(out + x_from, in + x_from + offset.x(), sizeof(T) * (x_to - x_from));
    std::fill(out, out + x_from, fill);
    std::fill(out + x_to, out + nx, fill);
  }
}

// The boxes [lo, hi) of the voxels entering a grid of `dims` that moves by
// `offset` (after the move): one slab per axis moved along, at the side
// moved to (slabs of two axes overlap in their corner).
inline std::vector<std::pair<Eigen::Vector3i, Eigen::Vector3i>> EnteringSlabs(
    const Eigen::Vector3i& dims, const Eigen::Vector3i& offset) {
  std::vector<std::pair<Eigen::Vector3i, Eigen::Vector3i>> slabs;
  for (int a = 0; a < 3; ++a) {
    if (offset[a] == 0) continue;
    Eigen::Vector3i lo = Eigen::Vector3i::Zero(), hi = dims;
    if (offset[a] > 0) {
      lo[a] = std::max(0, dims[a] - offset[a]);
    } else {
      hi[a] = std::min(dims[a], -offset[a]);
    }
    slabs.emplace_back(lo, hi);
  }
  return slabs;
}

}  // namespace eva
