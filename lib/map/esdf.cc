#include "eva/map/esdf.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "distance_transform.h"
#include "eva/common/avx2_clone.h"
#include "eva/common/error.h"
#include "eva/map/grid_shift.h"

namespace eva {

namespace {

// The signed distance of a voxel from its squared distance (voxel units) to
// the nearest voxel of the other kind; see esdf.h for the convention.
inline float SignedDistance(float squared, bool occupied, float resolution, float far) {
  if (squared == internal::kNoSeed) return occupied ? -far : far;
  const float d = std::sqrt(squared) * resolution - 0.5f * resolution;
  return occupied ? -d : d;
}

// out[i] = min(out[i], the distance from squared[i]) at the free voxels of a
// row of n; branch-free (kNoSeed gives +inf, which the minimum ignores).
// Element-wise, so the same floats at any vector width.
EVA_ALSO_FOR_AVX2 void LowerFreeVoxels(const float* squared, const uint8_t* occupied, int n,
                                       float resolution, float* out) {
  for (int i = 0; i < n; ++i) {
    const float d = std::sqrt(squared[i]) * resolution - 0.5f * resolution;
    out[i] = occupied[i] == 0 ? std::min(out[i], d) : out[i];
  }
}

void FillSummary(int64_t voxels, int64_t occupied, float min_d, float max_d,
                 std::chrono::steady_clock::time_point start, EsdfSummary* summary) {
  summary->voxels = voxels;
  summary->occupied_voxels = occupied;
  summary->min_distance_m = voxels > 0 ? min_d : 0.0f;
  summary->max_distance_m = voxels > 0 ? max_d : 0.0f;
  summary->build_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// The index of voxel v in the box [lo, hi), laid out x fastest.
inline int64_t BoxIndex(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                        const Eigen::Vector3i& v) {
  const Eigen::Vector3i box = hi - lo, c = v - lo;
  return (static_cast<int64_t>(c.z()) * box.y() + c.y()) * box.x() + c.x();
}

// Distance (m) from a voxel's centre to the nearest face of the box [lo, hi)
// that is not the grid's own border: the box's transform is exact for
// distances up to it.
inline float FaceDistance(const GridSpec& spec, const Eigen::Vector3i& lo,
                          const Eigen::Vector3i& hi, const Eigen::Vector3i& v, float far) {
  const float res = static_cast<float>(spec.resolution_m);
  float d = far;
  for (int a = 0; a < 3; ++a) {
    if (lo[a] > 0) d = std::min(d, (v[a] - lo[a] + 0.5f) * res);
    if (hi[a] < spec.dims[a]) d = std::min(d, (hi[a] - v[a] - 0.5f) * res);
  }
  return d;
}

// The summary of the values of the box [lo, hi).
void SummarizeBox(const OccupancyGrid& grid, const std::vector<float>& values,
                  const Eigen::Vector3i& lo, const Eigen::Vector3i& hi,
                  std::chrono::steady_clock::time_point start, float far, EsdfSummary* summary) {
  int64_t voxels = 0, occupied = 0;
  float min_d = far, max_d = -far;
  for (int k = lo.z(); k < hi.z(); ++k) {
    for (int j = lo.y(); j < hi.y(); ++j) {
      const int64_t row = grid.spec().Index(lo.x(), j, k);
      for (int i = 0; i < hi.x() - lo.x(); ++i, ++voxels) {
        occupied += grid.cells()[row + i] != 0;
        min_d = std::min(min_d, values[row + i]);
        max_d = std::max(max_d, values[row + i]);
      }
    }
  }
  FillSummary(voxels, occupied, min_d, max_d, start, summary);
}

}  // namespace

Esdf::Esdf(const GridSpec& spec) : spec_(spec), far_distance_m_(FarDistance(spec)) {}

Esdf Esdf::Compute(const OccupancyGrid& grid, EsdfSummary* summary) {
  Esdf esdf(grid.spec());
  esdf.RecomputeBox(grid, Eigen::Vector3i::Zero(), grid.spec().dims, summary);
  return esdf;
}

Esdf Esdf::FromValues(const GridSpec& spec, std::vector<float> values) {
  if (static_cast<int64_t>(values.size()) != spec.NumVoxels()) {
    throw Error("ESDF values: " + std::to_string(values.size()) + " values for a grid of " +
                std::to_string(spec.NumVoxels()) + " voxels");
  }
  for (float v : values) {
    if (!std::isfinite(v)) throw Error("ESDF values: a value is not finite");
  }
  Esdf esdf(spec);
  esdf.values_ = std::move(values);
  return esdf;
}

void Esdf::UpdateAfterAddingObstacles(const OccupancyGrid& grid, const Eigen::Vector3i& changed_lo,
                                      const Eigen::Vector3i& changed_hi, double radius_m,
                                      EsdfSummary* summary, std::vector<float>* scratch) {
  CheckGrid(grid);
  const auto start = std::chrono::steady_clock::now();
  const int pad = UpdatePad(radius_m);
  Eigen::Vector3i changed_lo_in, changed_hi_in, lo, hi;
  GrownBox(changed_lo, changed_hi, 0, &changed_lo_in, &changed_hi_in);
  GrownBox(changed_lo, changed_hi, pad, &lo, &hi);
  const uint8_t* cells = grid.cells().data();
  const float res = static_cast<float>(spec_.resolution_m);
  const float far = static_cast<float>(far_distance_m_);

  // Free voxels: the nearest obstacle is an old one, and the old value is
  // exact below the radius, or one of the changed box, which the transform of
  // the changed box's obstacles alone finds: the minimum of the two. Free
  // voxels farther than the radius from the changed box cannot come nearer
  // than the radius to it.
  std::vector<float> local;
  std::vector<float>& squared = scratch != nullptr ? *scratch : local;
  internal::SquaredDistanceToOccupiedIn(spec_, cells, lo, hi, changed_lo_in, changed_hi_in,
                                        &squared);
  const Eigen::Vector3i box = hi - lo;
  for (int k = lo.z(), b = 0; k < hi.z(); ++k) {
    for (int j = lo.y(); j < hi.y(); ++j, b += box.x()) {
      const int64_t row = spec_.Index(lo.x(), j, k);
      LowerFreeVoxels(squared.data() + b, cells + row, box.x(), res, values_.data() + row);
    }
  }

  // Occupied voxels: the depth (the distance to the nearest free voxel) from
  // the transform of the changed box grown by `depth_pad`, which is exact
  // where it is within the box: grown until it is for every newly occupied
  // voxel (all in the changed box) or as far as the free voxels' box. Newly
  // occupied voxels get it, older ones where it is exact.
  std::vector<float> depth;
  Eigen::Vector3i depth_lo, depth_hi;
  const auto exact_in_box = [&](const Eigen::Vector3i& v, float d) {
    return -d + 0.5f * res <= FaceDistance(spec_, depth_lo, depth_hi, v, far);
  };
  for (int depth_pad = std::min(1, pad);; depth_pad = std::min(2 * depth_pad, pad)) {
    GrownBox(changed_lo_in, changed_hi_in, depth_pad, &depth_lo, &depth_hi);
    internal::SquaredDistanceToOtherKind(spec_, cells, depth_lo, depth_hi, &depth);
    bool resolved = true;
    for (int k = changed_lo_in.z(); resolved && depth_pad < pad && k < changed_hi_in.z(); ++k) {
      for (int j = changed_lo_in.y(); resolved && j < changed_hi_in.y(); ++j) {
        for (int i = changed_lo_in.x(); i < changed_hi_in.x(); ++i) {
          const Eigen::Vector3i v(i, j, k);
          const int64_t index = spec_.Index(v);
          if (cells[index] == 0 || values_[index] <= 0.0f) continue;
          const float d = SignedDistance(depth[BoxIndex(depth_lo, depth_hi, v)], true, res, far);
          if (!exact_in_box(v, d)) {
            resolved = false;
            break;
          }
        }
      }
    }
    if (resolved || depth_pad >= pad) break;
  }
  for (int k = depth_lo.z(), b = 0; k < depth_hi.z(); ++k) {
    for (int j = depth_lo.y(); j < depth_hi.y(); ++j) {
      const int64_t row = spec_.Index(depth_lo.x(), j, k);
      for (int i = depth_lo.x(); i < depth_hi.x(); ++i, ++b) {
        const int64_t index = row + (i - depth_lo.x());
        if (cells[index] == 0) continue;
        const float d = SignedDistance(depth[b], true, res, far);
        if (values_[index] > 0.0f || exact_in_box({i, j, k}, d)) values_[index] = d;
      }
    }
  }
  if (summary != nullptr) SummarizeBox(grid, values_, lo, hi, start, far, summary);
}

void Esdf::UpdateAfterChange(const OccupancyGrid& grid, const Eigen::Vector3i& changed_lo,
                             const Eigen::Vector3i& changed_hi, double radius_m,
                             EsdfSummary* summary, std::vector<float>* scratch) {
  CheckGrid(grid);
  const auto start = std::chrono::steady_clock::now();
  const int pad = UpdatePad(radius_m);
  // Voxels within `pad` of the change are rewritten from a transform of the
  // box twice as far out: every voxel of the other kind within radius_m of
  // them lies in it. Farther voxels cannot have changed below radius_m.
  Eigen::Vector3i lo, hi, write_lo, write_hi;
  GrownBox(changed_lo, changed_hi, 2 * pad, &lo, &hi);
  GrownBox(changed_lo, changed_hi, pad, &write_lo, &write_hi);
  std::vector<float> local;
  std::vector<float>& squared = scratch != nullptr ? *scratch : local;
  internal::SquaredDistanceToOtherKind(spec_, grid.cells().data(), lo, hi, &squared);
  const Eigen::Vector3i box = hi - lo;
  const float res = static_cast<float>(spec_.resolution_m);
  const float far = static_cast<float>(far_distance_m_);
  int64_t voxels = 0, occupied = 0;
  float min_d = far, max_d = -far;
  for (int k = write_lo.z(); k < write_hi.z(); ++k) {
    for (int j = write_lo.y(); j < write_hi.y(); ++j) {
      const int64_t row = spec_.Index(write_lo.x(), j, k);
      const int64_t b = (static_cast<int64_t>(k - lo.z()) * box.y() + (j - lo.y())) * box.x() +
                        (write_lo.x() - lo.x());
      for (int i = 0; i < write_hi.x() - write_lo.x(); ++i, ++voxels) {
        const bool occ = grid.cells()[row + i] != 0;
        occupied += occ;
        const float d = SignedDistance(squared[b + i], occ, res, far);
        values_[row + i] = d;
        min_d = std::min(min_d, d);
        max_d = std::max(max_d, d);
      }
    }
  }
  if (summary != nullptr) FillSummary(voxels, occupied, min_d, max_d, start, summary);
}

void Esdf::ClampTo(double limit_m) {
  const float limit = static_cast<float>(limit_m);
  for (float& v : values_) v = std::clamp(v, -limit, limit);
}

void Esdf::ShiftWindow(const OccupancyGrid& grid, const Eigen::Vector3i& offset, double radius_m,
                       EsdfSummary* summary, std::vector<float>* scratch, bool clamped) {
  const auto start = std::chrono::steady_clock::now();
  const GridSpec moved = spec_.Shifted(offset);
  if (grid.spec() != moved) throw Error("ESDF shift: the occupancy grid is not the moved window");
  const int pad = UpdatePad(radius_m);
  const float res = static_cast<float>(spec_.resolution_m);
  const float far = static_cast<float>(far_distance_m_);
  spec_ = moved;
  if ((offset.cwiseAbs().array() >= spec_.dims.array()).any()) {  // Nothing kept.
    RecomputeBox(grid, Eigen::Vector3i::Zero(), spec_.dims, summary);
    if (clamped) ClampTo(radius_m);
    return;
  }
  // What an entering voxel holds until a voxel of the other kind is found.
  const float placeholder = clamped ? static_cast<float>(radius_m) : far;
  ShiftValues(spec_.dims, offset, placeholder, &values_);
  const uint8_t* cells = grid.cells().data();
  // The entering voxels, placed on their side: far from the other kind.
  const auto slabs = EnteringSlabs(spec_.dims, offset);
  for (const auto& [lo, hi] : slabs) {
    for (int k = lo.z(); k < hi.z(); ++k) {
      for (int j = lo.y(); j < hi.y(); ++j) {
        const int64_t row = spec_.Index(lo.x(), j, k);
        for (int i = 0; i < hi.x() - lo.x(); ++i) {
          if (cells[row + i] != 0) values_[row + i] = -placeholder;
        }
      }
    }
  }
  std::vector<float> local;
  std::vector<float>& squared = scratch != nullptr ? *scratch : local;
  int64_t voxels = 0, occupied = 0;
  float min_d = far, max_d = -far;
  for (const auto& [slab_lo, slab_hi] : slabs) {
    Eigen::Vector3i lo, hi;
    GrownBox(slab_lo, slab_hi, pad, &lo, &hi);
    // One kind only in the box: nothing within it to measure to.
    bool any_free = false, any_occupied = false;
    for (int k = lo.z(); k < hi.z() && !(any_free && any_occupied); ++k) {
      for (int j = lo.y(); j < hi.y(); ++j) {
        const uint8_t* row = cells + spec_.Index(lo.x(), j, k);
        for (int i = 0; i < hi.x() - lo.x(); ++i) (row[i] != 0 ? any_occupied : any_free) = true;
      }
    }
    if (!(any_free && any_occupied)) continue;
    internal::SquaredDistanceToOtherKind(spec_, cells, lo, hi, &squared);
    int64_t b = 0;
    for (int k = lo.z(); k < hi.z(); ++k) {
      for (int j = lo.y(); j < hi.y(); ++j) {
        const int64_t row = spec_.Index(lo.x(), j, k);
        for (int i = 0; i < hi.x() - lo.x(); ++i, ++b, ++voxels) {
          const bool occ = cells[row + i] != 0;
          const float d = SignedDistance(squared[b], occ, res, far);
          float& v = values_[row + i];
          v = occ ? std::max(v, d) : std::min(v, d);
          if (clamped) v = std::clamp(v, -placeholder, placeholder);
          occupied += occ;
          min_d = std::min(min_d, v);
          max_d = std::max(max_d, v);
        }
      }
    }
  }
  if (summary != nullptr) FillSummary(voxels, occupied, min_d, max_d, start, summary);
}

int Esdf::UpdatePad(double radius_m) const {
  if (!(radius_m >= 0.0) || !std::isfinite(radius_m)) {
    throw Error("ESDF update: the radius must be zero or positive");
  }
  return static_cast<int>(std::ceil(radius_m / spec_.resolution_m)) + 1;
}

void Esdf::GrownBox(const Eigen::Vector3i& lo_in, const Eigen::Vector3i& hi_in, int by,
                    Eigen::Vector3i* lo, Eigen::Vector3i* hi) const {
  *lo = (lo_in.array() - by).matrix().cwiseMax(0).cwiseMin(spec_.dims);
  *hi = (hi_in.array() + by).matrix().cwiseMax(*lo).cwiseMin(spec_.dims);
}

void Esdf::CheckGrid(const OccupancyGrid& grid) const {
  if (grid.spec() != spec_) {
    throw Error("ESDF update: the occupancy grid does not match the field's grid");
  }
}

void Esdf::RecomputeBox(const OccupancyGrid& grid, const Eigen::Vector3i& lo_in,
                        const Eigen::Vector3i& hi_in, EsdfSummary* summary) {
  CheckGrid(grid);
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Vector3i lo = lo_in.cwiseMax(0).cwiseMin(spec_.dims);
  const Eigen::Vector3i hi = hi_in.cwiseMax(lo).cwiseMin(spec_.dims);
  const Eigen::Vector3i box = hi - lo;
  const bool whole_grid = lo == Eigen::Vector3i::Zero() && hi == spec_.dims;

  // The whole grid is transformed straight into the field's own storage (no
  // second buffer to allocate and fault in); a sub-box goes through a scratch.
  std::vector<float> squared;
  internal::SquaredDistanceToOtherKind(spec_, grid.cells().data(), lo, hi, &squared);

  const float res = static_cast<float>(spec_.resolution_m);
  const float far = static_cast<float>(far_distance_m_);
  if (!whole_grid && static_cast<int64_t>(values_.size()) != spec_.NumVoxels()) {
    values_.assign(spec_.NumVoxels(), far);
  }
  float min_d = far;
  float max_d = -far;
  int64_t occupied = 0;
  int64_t b = 0;
  for (int k = 0; k < box.z(); ++k) {
    for (int j = 0; j < box.y(); ++j) {
      const int64_t row = spec_.Index(lo.x(), lo.y() + j, lo.z() + k);
      const uint8_t* cells = grid.cells().data() + row;
      float* out = whole_grid ? squared.data() + b : values_.data() + row;
      for (int i = 0; i < box.x(); ++i, ++b) {
        const bool occ = cells[i] != 0;
        occupied += occ;
        const float d = SignedDistance(squared[b], occ, res, far);
        out[i] = d;
        min_d = std::min(min_d, d);
        max_d = std::max(max_d, d);
      }
    }
  }
  if (whole_grid) values_ = std::move(squared);
  if (summary != nullptr) FillSummary(b, occupied, min_d, max_d, start, summary);
}

}  // namespace eva
