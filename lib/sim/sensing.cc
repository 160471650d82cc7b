#include "eva/sim/sensing.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "eva/common/enum_names.h"
#include "eva/common/error.h"
#include "eva/map/grid_shift.h"

namespace eva {

namespace {
constexpr EnumName<SensingMode> kSensingModeNames[] = {{SensingMode::kFull, "full"},
                                                       {SensingMode::kRange, "range"}};
}  // namespace

SensingMode ParseSensingMode(const std::string& name) {
  return ParseEnum(kSensingModeNames, name, "sensing mode");
}

std::string SensingModeName(SensingMode mode) { return NameOf(kSensingModeNames, mode); }

bool SensingOptions::IsValid(std::string* error) const {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  std::string e;
  if (!positive(range_m) || !positive(max_height_difference_m)) {
    e = "range and height difference must be positive";
  } else if (!positive(period_s)) {
    e = "period must be positive";
  } else if (!std::isfinite(inflation_radius_m) || inflation_radius_m < 0.0) {
    e = "inflation radius must be zero or positive";
  } else if (!std::isfinite(esdf_update_radius_m) || esdf_update_radius_m < 0.0) {
    e = "ESDF update radius must be zero or positive";
  } else if (!std::isfinite(near_range_m) || near_range_m < 0.0) {
    e = "near range must be zero or positive";
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = "sensing: " + e;
  return false;
}

Sensor::Sensor(const OccupancyGrid& true_map, const SensingOptions& options)
    : Sensor(std::make_shared<const SparseOccupancy>(SparseOccupancy::FromGrid(true_map)),
             true_map.spec(), options) {}

Sensor::Sensor(std::shared_ptr<const SparseOccupancy> true_map, const GridSpec& window,
               const SensingOptions& options)
    : options_(options), true_(std::move(true_map)) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  offset_ = true_->OffsetOf(window);
  // The same dilation as OccupancyGrid::Inflate, the voxel itself included.
  inflation_ball_ = InflationBall(options.inflation_radius_m, window.resolution_m);
  inflation_ball_.push_back(Eigen::Vector3i::Zero());
  known_ = OccupancyGrid(window);
  if (options.mode == SensingMode::kFull) {
    true_->CopyInto(&known_);
    known_.Inflate(options.inflation_radius_m);
    FillKnown(Eigen::Vector3i::Zero(), window.dims);  // The inflation of obstacles beyond it.
    esdf_ = Esdf::Compute(known_);
    return;
  }
  esdf_ =
      Esdf::FromValues(window, std::vector<float>(window.NumVoxels(), Esdf::FarDistance(window)));
  revealed_ = SparseOccupancy(true_->spec());
  true_obstacles_ = true_->CountOccupied();
  if (separate_local()) {
    seen_.assign(window.NumVoxels(), 0);
    seen_world_ = SparseOccupancy(true_->spec());
    unseen_voxels_ = window.NumVoxels();
    local_ = OccupancyGrid(window);
    local_.Fill(true);
    local_esdf_ = Esdf::FromValues(
        window, std::vector<float>(window.NumVoxels(), -Esdf::FarDistance(window)));
  }
}

void Sensor::StampInflation(const Eigen::Vector3i& m, Eigen::Vector3i* lo, Eigen::Vector3i* hi) {
  const GridSpec& spec = known_.spec();
  for (const Eigen::Vector3i& o : inflation_ball_) {
    const Eigen::Vector3i w = m + o - offset_;
    if (!spec.Contains(w) || known_.IsOccupied(w)) continue;
    known_.SetOccupied(w);
    *lo = lo->cwiseMin(w);
    *hi = hi->cwiseMax(w + Eigen::Vector3i::Ones());
  }
}

void Sensor::FillKnown(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
  int reach = 0;  // Of the inflation ball, in voxels.
  for (const Eigen::Vector3i& o : inflation_ball_) reach = std::max(reach, o.cwiseAbs().maxCoeff());
  const Eigen::Vector3i from = lo + offset_ - Eigen::Vector3i::Constant(reach);
  const Eigen::Vector3i to = hi + offset_ + Eigen::Vector3i::Constant(reach);
  Eigen::Vector3i changed_lo = known_.spec().dims, changed_hi = Eigen::Vector3i::Zero();
  const auto stamp = [&](const Eigen::Vector3i& m) { StampInflation(m, &changed_lo, &changed_hi); };
  if (options_.mode == SensingMode::kFull) {
    true_->ForEachOccupied(from, to, stamp);
  } else {
    revealed_.ForEachOccupied(from, to, stamp);
  }
}

void Sensor::FillLocal(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi) {
  const GridSpec& spec = known_.spec();
  for (int k = lo.z(); k < hi.z(); ++k) {
    for (int j = lo.y(); j < hi.y(); ++j) {
      for (int i = lo.x(); i < hi.x(); ++i) {
        const int64_t index = spec.Index(i, j, k);
        local_.SetOccupied(index, known_.IsOccupied(index) || !seen_[index]);
      }
    }
  }
}

void Sensor::ShiftWindow(const Eigen::Vector3i& offset) {
  if (offset == Eigen::Vector3i::Zero()) return;
  offset_ += offset;
  const GridSpec before = known_.spec();
  known_.Shift(offset);
  const auto slabs = EnteringSlabs(before.dims, offset);
  for (const auto& [lo, hi] : slabs) FillKnown(lo, hi);
  esdf_.ShiftWindow(known_, offset, options_.esdf_update_radius_m, nullptr, &scratch_);
  if (!separate_local()) return;
  ShiftValues(before.dims, offset, uint8_t{0}, &seen_);
  for (const auto& [lo, hi] : slabs) {
    seen_world_.ForEachOccupied(lo + offset_, hi + offset_, [&](const Eigen::Vector3i& m) {
      seen_[known_.spec().Index(m - offset_)] = 1;
    });
  }
  unseen_voxels_ = std::count(seen_.begin(), seen_.end(), uint8_t{0});
  local_.Shift(offset, true);
  for (const auto& [lo, hi] : slabs) FillLocal(lo, hi);
  local_esdf_.ShiftWindow(local_, offset, options_.esdf_update_radius_m, nullptr, &local_scratch_);
}

bool Sensor::InView(const Eigen::Vector3d& d, const Eigen::Vector2d& heading) const {
  const double d2 = d.squaredNorm();
  if (separate_local() && d2 <= options_.near_range_m * options_.near_range_m) return true;
  return d2 <= options_.range_m * options_.range_m &&
         std::abs(d.z()) <= options_.max_height_difference_m &&
         (!options_.front_half_space || d.head<2>().dot(heading) >= 0.0);
}

void Sensor::MarkSeen(const Eigen::Vector3d& position_m, const Eigen::Vector2d& heading,
                      Eigen::Vector3i* lo, Eigen::Vector3i* hi) {
  const GridSpec& spec = known_.spec();
  const GridSpec& map = true_->spec();
  const double up = std::max(options_.max_height_difference_m, options_.near_range_m);
  const Eigen::Vector3d extent(Reach(), Reach(), up);
  // In the map's voxels: what is seen beyond the window is kept too, for
  // when the window gets there.
  const Eigen::Vector3i from = map.VoxelOf(position_m - extent).cwiseMax(0);
  const Eigen::Vector3i to =
      map.VoxelOf(position_m + extent).cwiseMin(map.dims - Eigen::Vector3i::Ones());
  for (int k = from.z(); k <= to.z(); ++k) {
    for (int j = from.y(); j <= to.y(); ++j) {
      for (int i = from.x(); i <= to.x(); ++i) {
        const Eigen::Vector3i m(i, j, k), v = m - offset_;
        const bool inside = spec.Contains(v);
        if (inside ? seen_[spec.Index(v)] != 0 : seen_world_.IsOccupied(m)) continue;
        if (!InView(map.Centre(m) - position_m, heading)) continue;
        seen_world_.Set(m);
        if (!inside) continue;
        seen_[spec.Index(v)] = 1;
        --unseen_voxels_;
        *lo = lo->cwiseMin(v);
        *hi = hi->cwiseMax(v + Eigen::Vector3i::Ones());
      }
    }
  }
}

SensingUpdate Sensor::Sense(const Eigen::Vector3d& position_m, double heading_rad) {
  SensingUpdate update;
  if (options_.mode == SensingMode::kFull) return update;
  const auto start = std::chrono::steady_clock::now();
  const GridSpec& spec = known_.spec();
  const Eigen::Vector2d heading(std::cos(heading_rad), std::sin(heading_rad));
  Eigen::Vector3i lo = spec.dims, hi = Eigen::Vector3i::Zero();
  // The true obstacle voxels within reach not revealed yet, a block at a
  // time; those in view are revealed (and stay so) and inflated.
  const GridSpec& map = true_->spec();
  const double up =
      std::max(options_.max_height_difference_m, separate_local() ? options_.near_range_m : 0.0);
  const Eigen::Vector3d extent(Reach(), Reach(), up);
  const Eigen::Vector3i from = map.VoxelOf(position_m - extent);
  const Eigen::Vector3i to = map.VoxelOf(position_m + extent) + Eigen::Vector3i::Ones();
  true_->ForEachOccupiedNotIn(&revealed_, from, to, [&](const Eigen::Vector3i& m) {
    if (!InView(map.Centre(m) - position_m, heading)) return false;
    ++update.revealed_voxels;
    StampInflation(m, &lo, &hi);
    return true;
  });
  revealed_count_ += update.revealed_voxels;
  const auto non_empty = [](const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
    return (b.array() > a.array()).all();
  };
  update.map_changed = non_empty(lo, hi);
  if (update.map_changed) {
    esdf_.UpdateAfterAddingObstacles(known_, lo, hi, options_.esdf_update_radius_m, nullptr,
                                     &scratch_);
  }
  if (separate_local()) {
    // The local map changes where voxels were seen and where known obstacles
    // grew (their inflation can reach voxels seen before).
    Eigen::Vector3i local_lo = lo, local_hi = hi;
    MarkSeen(position_m, heading, &local_lo, &local_hi);
    if (non_empty(local_lo, local_hi)) {
      for (int k = local_lo.z(); k < local_hi.z(); ++k) {
        for (int j = local_lo.y(); j < local_hi.y(); ++j) {
          for (int i = local_lo.x(); i < local_hi.x(); ++i) {
            const int64_t index = spec.Index(i, j, k);
            local_.SetOccupied(index, known_.IsOccupied(index) || !seen_[index]);
          }
        }
      }
      local_esdf_.UpdateAfterChange(local_, local_lo, local_hi, options_.esdf_update_radius_m,
                                    nullptr, &local_scratch_);
    }
  }
  update.update_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return update;
}

}  // namespace eva
