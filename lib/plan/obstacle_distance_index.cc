#include "eva/plan/obstacle_distance_index.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "eva/common/error.h"

namespace eva {

ObstacleDistanceIndex::ObstacleDistanceIndex(double cell_size_m) : cell_size_m_(cell_size_m) {
  if (!(cell_size_m > 0.0) || !std::isfinite(cell_size_m)) {
    throw Error("obstacle distance index: the cell size must be positive");
  }
}

void ObstacleDistanceIndex::Rebuild(const OccupancyGrid& grid) {
  const GridSpec& spec = grid.spec();
  const Eigen::Vector3d extent = spec.dims.cast<double>() * spec.resolution_m;
  for (int a = 0; a < 3; ++a) {
    dims_[a] = std::max(1, static_cast<int>(std::ceil(extent[a] / cell_size_m_)));
  }
  cells_.assign(static_cast<size_t>(dims_.prod()), {});
  points_ = 0;
  indexed_ = grid.cells();
  indexed_spec_ = spec;
  for (int64_t i = 0; i < static_cast<int64_t>(indexed_.size()); ++i) {
    if (indexed_[static_cast<size_t>(i)] != 0) Add(spec, i);
  }
}

void ObstacleDistanceIndex::Update(const OccupancyGrid& grid) {
  const GridSpec& spec = grid.spec();
  const std::vector<uint8_t>& now = grid.cells();
  if (spec != indexed_spec_) {
    Rebuild(grid);
    return;
  }
  // Equal stretches are skipped a block at a time.
  constexpr size_t kBlock = 64;
  const size_t n = now.size();
  for (size_t start = 0; start < n; start += kBlock) {
    const size_t len = std::min(kBlock, n - start);
    if (std::memcmp(now.data() + start, indexed_.data() + start, len) == 0) continue;
    for (size_t i = start; i < start + len; ++i) {
      if (now[i] == indexed_[i]) continue;
      if (now[i] == 0) {  // Freed: the buckets cannot drop one point.
        Rebuild(grid);
        return;
      }
      indexed_[i] = now[i];
      Add(spec, static_cast<int64_t>(i));
    }
  }
}

void ObstacleDistanceIndex::Add(const GridSpec& spec, int64_t voxel) {
  const Eigen::Vector3d c = spec.Centre(spec.VoxelOfIndex(voxel));
  Eigen::Vector3i cell = ((c - indexed_spec_.origin_m) / cell_size_m_).array().floor().cast<int>();
  cell = cell.cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  cells_[static_cast<size_t>(cell.x() + dims_.x() * (cell.y() + dims_.y() * cell.z()))].push_back(
      c.cast<float>());
  ++points_;
}

ObstacleDistance ObstacleDistanceIndex::Query(const Eigen::Vector3d& p_m, const Eigen::Matrix3d& q,
                                              double q_min, double max_range_m) const {
  ObstacleDistance result;
  double best_q2 = std::numeric_limits<double>::infinity();
  double best_e2 = std::numeric_limits<double>::infinity();
  const double range2 = max_range_m * max_range_m;
  // Distance (m) from the point to the box of a cell.
  const auto gap_to = [&](const Eigen::Vector3i& cell) {
    const Eigen::Vector3d lo = indexed_spec_.origin_m + cell.cast<double>() * cell_size_m_;
    return (lo - p_m)
        .cwiseMax(p_m - lo - Eigen::Vector3d::Constant(cell_size_m_))
        .cwiseMax(0.0)
        .norm();
  };
  // The point's cell, clamped into the grid, and its distance to that cell's box.
  const Eigen::Vector3d u = (p_m - indexed_spec_.origin_m) / cell_size_m_;
  Eigen::Vector3i centre = u.array().floor().cast<int>();
  centre = centre.cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  const double offset_m = gap_to(centre);
  const int max_ring = dims_.maxCoeff();
  const auto visit = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= dims_.x() || y >= dims_.y() || z >= dims_.z()) return;
    // No point of the cell is nearer than its box (less a micrometre for the
    // points' float rounding): a cell that cannot beat both minima is skipped.
    const double gap_m = std::max(0.0, gap_to({x, y, z}) - 1e-6);
    const double gap2 = gap_m * gap_m;
    if (gap2 > range2 || (gap2 > best_e2 && (1.0 - 1e-9) * q_min * gap2 > best_q2)) return;
    for (const Eigen::Vector3f& o :
         cells_[static_cast<size_t>(x + dims_.x() * (y + dims_.y() * z))]) {
      const Eigen::Vector3d d = p_m - o.cast<double>();
      const double e2 = d.squaredNorm();
      ++result.points_checked;
      if (e2 > range2) continue;
      best_e2 = std::min(best_e2, e2);
      best_q2 = std::min(best_q2, d.dot(q * d));
    }
  };
  for (int r = 0; r <= max_ring; ++r) {
    // No point of ring r is nearer than this (Euclidean).
    const double nearest_m = std::max(0.0, (r - 1) * cell_size_m_ - offset_m);
    if (nearest_m > max_range_m) break;
    if (q_min * nearest_m * nearest_m > best_q2 && nearest_m * nearest_m > best_e2) break;
    for (int dz = -r; dz <= r; ++dz) {
      for (int dy = -r; dy <= r; ++dy) {
        const bool face = std::abs(dz) == r || std::abs(dy) == r;
        for (int dx = -r; dx <= r; dx += face ? 1 : 2 * std::max(r, 1)) {
          visit(centre.x() + dx, centre.y() + dy, centre.z() + dz);
        }
      }
    }
  }
  result.found = std::isfinite(best_q2);
  result.q_distance_m = result.found ? std::sqrt(best_q2) : std::sqrt(q_min) * max_range_m;
  result.euclidean_distance_m = result.found ? std::sqrt(best_e2) : max_range_m;
  // Obstacles beyond the range are not looked for: never report more than
  // the range guarantees.
  result.q_distance_m = std::min(result.q_distance_m, std::sqrt(q_min) * max_range_m);
  return result;
}

}  // namespace eva
