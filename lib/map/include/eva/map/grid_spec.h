// GridSpec: the geometry of a regular voxel grid in the world frame (metres).
//
// Voxel (i, j, k) covers [origin + (i, j, k) * resolution, origin + (i+1, j+1,
// k+1) * resolution); its centre is origin + (i + 0.5, j + 0.5, k + 0.5) *
// resolution. Voxels are stored x fastest: index = i + nx * (j + ny * k).
// A GridSpec is a value type; it owns no voxel data.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace eva {

struct GridSpec {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();  // Min corner of voxel (0, 0, 0).
  double resolution_m = 0.1;                           // Edge length of a voxel.
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();      // Voxels along x, y, z.

  // The grid whose voxels cover [min_m, max_m], with the max corner rounded up
  // to a whole number of voxels. Throws eva::Error when the box has no volume
  // or the resolution is not a positive finite number.
  static GridSpec FromBounds(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m,
                             double resolution_m);

  // The smallest grid aligned to multiples of the resolution (voxel faces at
  // k * resolution) that contains every point of [min_m, max_m] strictly inside
  // a voxel. Used for bounds taken from the data.
  static GridSpec AlignedAround(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m,
                                double resolution_m);

  // The same voxels: origin, resolution and dimensions equal.
  bool operator==(const GridSpec& other) const {
    return origin_m == other.origin_m && resolution_m == other.resolution_m && dims == other.dims;
  }
  bool operator!=(const GridSpec& other) const { return !(*this == other); }

  int64_t NumVoxels() const {
    return static_cast<int64_t>(dims.x()) * dims.y() * static_cast<int64_t>(dims.z());
  }
  Eigen::Vector3d MaxCorner() const { return origin_m + dims.cast<double>() * resolution_m; }
  // The same grid moved by `offset` voxels.
  GridSpec Shifted(const Eigen::Vector3i& offset) const {
    GridSpec s = *this;
    s.origin_m += offset.cast<double>() * resolution_m;
    return s;
  }

  int64_t Index(int i, int j, int k) const {
    return i + static_cast<int64_t>(dims.x()) * (j + static_cast<int64_t>(dims.y()) * k);
  }
  int64_t Index(const Eigen::Vector3i& v) const { return Index(v.x(), v.y(), v.z()); }
  Eigen::Vector3i VoxelOfIndex(int64_t index) const;

  bool Contains(const Eigen::Vector3i& v) const {
    return (v.array() >= 0).all() && (v.array() < dims.array()).all();
  }
  // True when the point lies in [origin, MaxCorner()).
  bool Contains(const Eigen::Vector3d& p_m) const { return Contains(VoxelOf(p_m)); }

  // The voxel containing p (may lie outside the grid; check with Contains).
  Eigen::Vector3i VoxelOf(const Eigen::Vector3d& p_m) const;
  Eigen::Vector3d Centre(const Eigen::Vector3i& v) const {
    return origin_m + (v.cast<double>().array() + 0.5).matrix() * resolution_m;
  }

  // Memory the map layer needs for this grid (occupancy, signed distance field
  // and transform buffers), in bytes.
  double MapMemoryBytes() const;

  // Throws eva::Error naming `what` when MapMemoryBytes() exceeds the budget.
  void CheckMemoryBudget(double budget_bytes, const std::string& what) const;

  std::string DimsString() const;  // "nx x ny x nz"
};

}  // namespace eva
