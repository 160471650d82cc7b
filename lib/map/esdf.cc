#include "eva/map/esdf.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "eva/common/error.h"
#include "map/distance_transform.h"

namespace eva {

namespace {

// The signed distance of a voxel from its squared distance (voxel units) to
// the nearest voxel of the other kind; see esdf.h for the convention.
inline float SignedDistance(float squared, bool occupied, float resolution, float far) {
  if (squared == internal::kNoSeed) return occupied ? -far : far;
  const float d = std::sqrt(squared) * resolution - 0.5f * resolution;
  return occupied ? -d : d;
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
  Eigen::Vector3i lo, hi;
  GrownBox(changed_lo, changed_hi, UpdatePad(radius_m), &lo, &hi);
  const Eigen::Vector3i box = hi - lo;
  std::vector<float> local;
  std::vector<float>& squared = scratch != nullptr ? *scratch : local;
  internal::SquaredDistanceToOtherKind(spec_, grid.cells().data(), lo, hi, &squared);
  const float res = static_cast<float>(spec_.resolution_m);
  const float far = static_cast<float>(far_distance_m_);
  // Distance (m) from a voxel's centre to the nearest face of the box that is
  // not the grid's own border: the box's transform is exact for distances up
  // to it.
  const auto face = [&](int axis, int i) {
    float d = far;
    if (lo[axis] > 0) d = std::min(d, (i - lo[axis] + 0.5f) * res);
    if (hi[axis] < spec_.dims[axis]) d = std::min(d, (hi[axis] - i - 0.5f) * res);
    return d;
  };
  int64_t b = 0, occupied = 0;
  float min_d = far, max_d = -far;
  for (int k = lo.z(); k < hi.z(); ++k) {
    const float face_k = face(2, k);
    for (int j = lo.y(); j < hi.y(); ++j) {
      const float face_jk = std::min(face_k, face(1, j));
      const int64_t row = spec_.Index(lo.x(), j, k);
      const uint8_t* cells = grid.cells().data() + row;
      float* out = values_.data() + row;
      for (int i = 0; i < box.x(); ++i, ++b) {
        const bool occ = cells[i] != 0;
        occupied += occ;
        const float d = SignedDistance(squared[b], occ, res, far);
        float& value = out[i];
        if (!occ) {
          // Both the old value and the box's are at least the true distance,
          // and one of them is it (module doc): their minimum.
          value = std::min(value, d);
        } else if (value > 0.0f || -d + 0.5f * res <= std::min(face_jk, face(0, lo.x() + i))) {
          value = d;  // Newly occupied, or exact within the box.
        }
        min_d = std::min(min_d, value);
        max_d = std::max(max_d, value);
      }
    }
  }
  if (summary != nullptr) FillSummary(b, occupied, min_d, max_d, start, summary);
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
  if (grid.spec().dims != spec_.dims || grid.spec().origin_m != spec_.origin_m ||
      grid.spec().resolution_m != spec_.resolution_m) {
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
