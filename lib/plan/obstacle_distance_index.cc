#include "eva/plan/obstacle_distance_index.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "eva/common/avx2_clone.h"
#include "eva/common/error.h"

namespace eva {

namespace {

// Lowers *best_e2 to the least squared distance (m^2) from p to the points
// (x[i], y[i], z[i]) not farther than range2 (m^2) and, with q, *best_q2 to
// their least |p - o|_Q^2. Each point's sums are those of the Eigen
// expressions the index used, d.squaredNorm() and d.dot(q * d) for a
// Vector3d d = p - o (Eigen 3.4 at two doubles a packet: the first two
// products paired, the third added; (q d)_2 = q20 d0 + (q21 d1 + q22 d2), as
// its unrolled sum of a non-contiguous row), so the minima are the same
// floats; they are taken four points at a time (GCC's vector extension, one
// AVX register where AVX2 is there), and a minimum does not depend on the
// order of the points.
template <class T>
[[gnu::always_inline]] inline void SquaredNorms(const T& dx, const T& dy, const T& dz,
                                                const Eigen::Matrix3d* q, T* e2, T* q2) {
  *e2 = (dx * dx + dy * dy) + dz * dz;
  if (q == nullptr) return;
  const Eigen::Matrix3d& m = *q;
  const T r0 = (m(0, 0) * dx + m(0, 1) * dy) + m(0, 2) * dz;
  const T r1 = (m(1, 0) * dx + m(1, 1) * dy) + m(1, 2) * dz;
  const T r2 = m(2, 0) * dx + (m(2, 1) * dy + m(2, 2) * dz);
  *q2 = (dx * r0 + dy * r1) + dz * r2;
}

EVA_ALSO_FOR_AVX2 void LowerByPoints(const float* x, const float* y, const float* z, int n,
                                     const Eigen::Vector3d& p, const Eigen::Matrix3d* q,
                                     double range2, double* best_e2, double* best_q2) {
  using Floats = float __attribute__((vector_size(16)));
  using Lanes = double __attribute__((vector_size(32)));
  const Lanes none = Lanes{} + std::numeric_limits<double>::infinity();
  Lanes lane_e2 = none, lane_q2 = none;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    Floats fx, fy, fz;
    std::memcpy(&fx, x + i, sizeof(fx));
    std::memcpy(&fy, y + i, sizeof(fy));
    std::memcpy(&fz, z + i, sizeof(fz));
    const Lanes dx = p.x() - __builtin_convertvector(fx, Lanes);
    const Lanes dy = p.y() - __builtin_convertvector(fy, Lanes);
    const Lanes dz = p.z() - __builtin_convertvector(fz, Lanes);
    Lanes e2, q2 = none;
    SquaredNorms(dx, dy, dz, q, &e2, &q2);
    const auto in_range = !(e2 > range2);
    lane_e2 = in_range && e2 < lane_e2 ? e2 : lane_e2;
    lane_q2 = in_range && q2 < lane_q2 ? q2 : lane_q2;
  }
  for (int l = 0; l < 4; ++l) {
    *best_e2 = std::min(*best_e2, lane_e2[l]);
    if (q != nullptr) *best_q2 = std::min(*best_q2, lane_q2[l]);
  }
  for (; i < n; ++i) {
    double e2, q2;
    SquaredNorms(p.x() - static_cast<double>(x[i]), p.y() - static_cast<double>(y[i]),
                 p.z() - static_cast<double>(z[i]), q, &e2, &q2);
    if (e2 > range2) continue;
    *best_e2 = std::min(*best_e2, e2);
    if (q != nullptr) *best_q2 = std::min(*best_q2, q2);
  }
}

}  // namespace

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
  filled_.assign(cells_.size(), 0);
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
  // Equal stretches are skipped a block at a time, and a large block at a
  // time (most of the grid does not change between two updates).
  constexpr size_t kBlock = 64, kLargeBlock = 64 * kBlock;
  const size_t n = now.size();
  const auto equal = [&](size_t start, size_t len) {
    return std::memcmp(now.data() + start, indexed_.data() + start, len) == 0;
  };
  for (size_t large = 0; large < n; large += kLargeBlock) {
    const size_t large_end = std::min(large + kLargeBlock, n);
    if (equal(large, large_end - large)) continue;
    for (size_t start = large; start < large_end; start += kBlock) {
      const size_t end = std::min(start + kBlock, large_end);
      if (equal(start, end - start)) continue;
      for (size_t i = start; i < end; ++i) {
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
}

void ObstacleDistanceIndex::Add(const GridSpec& spec, int64_t voxel) {
  const Eigen::Vector3d c = spec.Centre(spec.VoxelOfIndex(voxel));
  Eigen::Vector3i cell = ((c - indexed_spec_.origin_m) / cell_size_m_).array().floor().cast<int>();
  cell = cell.cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  const size_t at = static_cast<size_t>(cell.x() + dims_.x() * (cell.y() + dims_.y() * cell.z()));
  filled_[at] = 1;
  Cell& bucket = cells_[at];
  const Eigen::Vector3f point = c.cast<float>();
  bucket.lo = bucket.x.empty() ? point : bucket.lo.cwiseMin(point);
  bucket.hi = bucket.x.empty() ? point : bucket.hi.cwiseMax(point);
  // The box a query tests: the points' box grown by a micrometre (for
  // rounding).
  bucket.lo_m = bucket.lo.cast<double>() - Eigen::Vector3d::Constant(1e-6);
  bucket.hi_m = bucket.hi.cast<double>() + Eigen::Vector3d::Constant(1e-6);
  bucket.x.push_back(point.x());
  bucket.y.push_back(point.y());
  bucket.z.push_back(point.z());
  ++points_;
}

ObstacleDistance ObstacleDistanceIndex::Query(const Eigen::Vector3d& p_m, const Eigen::Matrix3d& q,
                                              double q_min, double max_range_m) const {
  return Search<true>(p_m, q, q_min, max_range_m);
}

ObstacleDistance ObstacleDistanceIndex::EuclideanQuery(const Eigen::Vector3d& p_m,
                                                       double max_range_m) const {
  return Search<false>(p_m, Eigen::Matrix3d::Identity(), 1.0, max_range_m);
}

template <bool kWithQ>
ObstacleDistance ObstacleDistanceIndex::Search(const Eigen::Vector3d& p_m, const Eigen::Matrix3d& q,
                                               double q_min, double max_range_m) const {
  ObstacleDistance result;
  double best_q2 = std::numeric_limits<double>::infinity();
  double best_e2 = std::numeric_limits<double>::infinity();
  const double range2 = max_range_m * max_range_m;
  // Q = sum_i lambda_i u_i u_i^T, so over a box |x|_Q^2 >= sum_i lambda_i
  // m_i^2, m_i the least |u_i . x| over the box: much tighter than q_min
  // times the squared distance to the box when Q is anisotropic.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Eigen::Vector3d lambda = Eigen::Vector3d::Ones();
  if constexpr (kWithQ) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
    eigen.computeDirect(q);
    axes = eigen.eigenvectors();
    lambda = eigen.eigenvalues().cwiseMax(0.0);
  }
  // The squared distance (m^2) from the point to the box [lo, hi] (m).
  const auto squared_gap = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return (lo - p_m).cwiseMax(p_m - hi).cwiseMax(0.0).squaredNorm();
  };
  // The lower bound above of |x - p|_Q^2 over the box (and q_min times its
  // squared distance e2).
  const auto q_floor = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double e2) {
    const Eigen::Vector3d a = lo - p_m, b = hi - p_m;
    double sum = 0.0;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d ua = axes.col(i).cwiseProduct(a), ub = axes.col(i).cwiseProduct(b);
      const double low = ua.cwiseMin(ub).sum(), high = ua.cwiseMax(ub).sum();
      const double m = low > 0.0 ? low : (high < 0.0 ? -high : 0.0);
      sum += lambda[i] * m * m;
    }
    return std::max(sum, q_min * e2);
  };
  // The point's cell, clamped into the grid, and its distance to that cell's box.
  const Eigen::Vector3d u = (p_m - indexed_spec_.origin_m) / cell_size_m_;
  Eigen::Vector3i centre = u.array().floor().cast<int>();
  centre = centre.cwiseMax(0).cwiseMin(dims_ - Eigen::Vector3i::Ones());
  const Eigen::Vector3d centre_lo = indexed_spec_.origin_m + centre.cast<double>() * cell_size_m_;
  const double offset_m =
      std::sqrt(squared_gap(centre_lo, centre_lo + Eigen::Vector3d::Constant(cell_size_m_)));
  const int max_ring = dims_.maxCoeff();
  const auto visit = [&](int x, int y, int z) {
    const size_t at = static_cast<size_t>(x + dims_.x() * (y + dims_.y() * z));
    if (!filled_[at]) return;
    const Cell& cell = cells_[at];
    // No point of the cell is nearer than the box of its points (grown by a
    // micrometre, and less a relative 1e-9 in Q, for rounding): a cell that
    // cannot beat both minima is skipped.
    const Eigen::Vector3d& lo = cell.lo_m;
    const Eigen::Vector3d& hi = cell.hi_m;
    const double e2 = squared_gap(lo, hi);
    if (e2 > range2) return;
    if constexpr (kWithQ) {
      if (e2 > best_e2 && (1.0 - 1e-9) * q_floor(lo, hi, e2) > best_q2) return;
    } else if (e2 > best_e2) {
      return;
    }
    const int size = static_cast<int>(cell.x.size());
    LowerByPoints(cell.x.data(), cell.y.data(), cell.z.data(), size, p_m, kWithQ ? &q : nullptr,
                  range2, &best_e2, &best_q2);
    result.points_checked += size;
  };
  for (int r = 0; r <= max_ring; ++r) {
    // No point of ring r is nearer than this (Euclidean).
    const double nearest_m = std::max(0.0, (r - 1) * cell_size_m_ - offset_m);
    if (nearest_m > max_range_m) break;
    if (nearest_m * nearest_m > best_e2 && (!kWithQ || q_min * nearest_m * nearest_m > best_q2)) {
      break;
    }
    // The ring's cells inside the grid: whole rows on its two z and two y
    // faces, the two x ends of the rows between.
    const Eigen::Vector3i from = (centre.array() - r).max(0);
    const Eigen::Vector3i to =
        (centre + Eigen::Vector3i::Constant(r)).cwiseMin(dims_ - Eigen::Vector3i::Ones());
    for (int z = from.z(); z <= to.z(); ++z) {
      for (int y = from.y(); y <= to.y(); ++y) {
        if (std::abs(z - centre.z()) == r || std::abs(y - centre.y()) == r) {
          for (int x = from.x(); x <= to.x(); ++x) visit(x, y, z);
        } else if (r > 0) {
          if (centre.x() - r >= 0) visit(centre.x() - r, y, z);
          if (centre.x() + r < dims_.x()) visit(centre.x() + r, y, z);
        }
      }
    }
  }
  if constexpr (!kWithQ) best_q2 = best_e2;  // |x|_I = |x|.
  result.found = std::isfinite(best_q2);
  result.q_distance_m = result.found ? std::sqrt(best_q2) : std::sqrt(q_min) * max_range_m;
  result.euclidean_distance_m = result.found ? std::sqrt(best_e2) : max_range_m;
  // Obstacles beyond the range are not looked for: never report more than
  // the range guarantees.
  result.q_distance_m = std::min(result.q_distance_m, std::sqrt(q_min) * max_range_m);
  return result;
}

}  // namespace eva
