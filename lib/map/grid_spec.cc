#include "eva/map/grid_spec.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "eva/common/error.h"

namespace eva {
namespace {

// Bytes per voxel kept while building a map: occupancy (1), the signed
// distance field (4) and two squared-distance buffers of the transform (8).
constexpr double kMapBytesPerVoxel = 13.0;

void CheckResolution(double resolution_m) {
  if (!std::isfinite(resolution_m) || resolution_m <= 0.0) {
    std::ostringstream msg;
    msg << "resolution must be a positive number of metres, got " << resolution_m;
    throw Error(msg.str());
  }
}

void CheckBox(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m) {
  if (!min_m.allFinite() || !max_m.allFinite()) throw Error("bounds contain NaN or infinity");
  for (int a = 0; a < 3; ++a) {
    if (!(max_m[a] > min_m[a])) {
      std::ostringstream msg;
      msg << "bounds have no volume along "
          << "xyz"[a] << ": min " << min_m[a] << " m, max " << max_m[a] << " m";
      throw Error(msg.str());
    }
  }
}

int VoxelCount(double extent_voxels) {
  // A small tolerance so that 4.0 / 0.1 = 40.000000000000007 stays 40 voxels.
  const double n = std::ceil(extent_voxels - 1e-9);
  if (n > std::numeric_limits<int>::max() / 2) {
    std::ostringstream msg;
    msg << "grid would have " << n << " voxels along one axis";
    throw Error(msg.str());
  }
  return std::max(1, static_cast<int>(n));
}

}  // namespace

GridSpec GridSpec::FromBounds(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m,
                              double resolution_m) {
  CheckResolution(resolution_m);
  CheckBox(min_m, max_m);
  GridSpec spec;
  spec.origin_m = min_m;
  spec.resolution_m = resolution_m;
  for (int a = 0; a < 3; ++a) spec.dims[a] = VoxelCount((max_m[a] - min_m[a]) / resolution_m);
  return spec;
}

GridSpec GridSpec::AlignedAround(const Eigen::Vector3d& min_m, const Eigen::Vector3d& max_m,
                                 double resolution_m) {
  CheckResolution(resolution_m);
  if (!min_m.allFinite() || !max_m.allFinite()) throw Error("bounds contain NaN or infinity");
  GridSpec spec;
  spec.resolution_m = resolution_m;
  for (int a = 0; a < 3; ++a) {
    // Round near-integers (1.2 / 0.1 = 11.999999999999998) to the integer;
    // the origin never exceeds min_m, so VoxelOf (which the rasterizer uses)
    // puts min_m inside; then grow until it puts max_m inside too.
    const double lo = std::floor(min_m[a] / resolution_m + 1e-9);
    spec.origin_m[a] = std::min(lo * resolution_m, min_m[a]);
    int n = std::max(1, VoxelCount(std::floor(max_m[a] / resolution_m + 1e-9) + 1.0 - lo));
    while (std::floor((max_m[a] - spec.origin_m[a]) / resolution_m) >= n) ++n;
    spec.dims[a] = n;
  }
  return spec;
}

Eigen::Vector3i GridSpec::VoxelOfIndex(int64_t index) const {
  const int64_t nxy = static_cast<int64_t>(dims.x()) * dims.y();
  const int k = static_cast<int>(index / nxy);
  const int64_t rest = index - k * nxy;
  return {static_cast<int>(rest % dims.x()), static_cast<int>(rest / dims.x()), k};
}

Eigen::Vector3i GridSpec::VoxelOf(const Eigen::Vector3d& p_m) const {
  const Eigen::Vector3d u = (p_m - origin_m) / resolution_m;
  Eigen::Vector3i v;
  for (int a = 0; a < 3; ++a) {
    // Clamp before the cast so far-away points cannot overflow int.
    const double f = std::floor(std::clamp(u[a], -1e9, 1e9));
    v[a] = static_cast<int>(f);
  }
  return v;
}

double GridSpec::MapMemoryBytes() const {
  return kMapBytesPerVoxel * static_cast<double>(dims.x()) * dims.y() * dims.z();
}

void GridSpec::CheckMemoryBudget(double budget_bytes, const std::string& what) const {
  const double need = MapMemoryBytes();
  if (need > budget_bytes) {
    std::ostringstream msg;
    msg.precision(3);
    msg << what << ": a grid of " << DimsString() << " voxels at " << resolution_m
        << " m would need " << need / 1e9 << " GB, over the memory budget of " << budget_bytes / 1e9
        << " GB (raise it with --max-memory-gb or coarsen --resolution)";
    throw Error(msg.str());
  }
}

std::string GridSpec::DimsString() const {
  std::ostringstream s;
  s << dims.x() << " x " << dims.y() << " x " << dims.z();
  return s.str();
}

}  // namespace eva
