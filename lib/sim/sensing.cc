#include "eva/sim/sensing.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "eva/common/enum_names.h"
#include "eva/common/error.h"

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

Sensor::Sensor(const OccupancyGrid& true_map, const SensingOptions& options) : options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  const GridSpec& spec = true_map.spec();
  if (options.mode == SensingMode::kFull) {
    known_ = true_map;
    known_.Inflate(options.inflation_radius_m);
    esdf_ = Esdf::Compute(known_);
    return;
  }
  known_ = OccupancyGrid(spec);
  esdf_ = Esdf::FromValues(spec, std::vector<float>(spec.NumVoxels(), Esdf::FarDistance(spec)));
  if (separate_local()) {
    seen_.assign(spec.NumVoxels(), 0);
    unseen_voxels_ = spec.NumVoxels();
    local_ = OccupancyGrid(spec);
    for (int64_t i = 0; i < spec.NumVoxels(); ++i) local_.SetOccupied(i);
    local_esdf_ =
        Esdf::FromValues(spec, std::vector<float>(spec.NumVoxels(), -Esdf::FarDistance(spec)));
  }
  // The occupied voxels by x, so that a sensing step scans only the slab
  // within reach, in index order for each x (a counting sort).
  const int nx = spec.dims.x();
  std::vector<int64_t> per_x(static_cast<size_t>(nx) + 1, 0);
  for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
    if (true_map.IsOccupied(i)) ++per_x[static_cast<size_t>(i % nx) + 1];
  }
  for (int x = 0; x < nx; ++x) per_x[x + 1] += per_x[x];
  hidden_.resize(static_cast<size_t>(per_x[nx]));
  for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
    if (true_map.IsOccupied(i))
      hidden_[static_cast<size_t>(per_x[i % nx]++)] = spec.VoxelOfIndex(i);
  }
  // The same dilation as OccupancyGrid::Inflate: centres within the radius.
  const int r = static_cast<int>(std::floor(options.inflation_radius_m / spec.resolution_m));
  const double r2 = std::pow(options.inflation_radius_m / spec.resolution_m, 2) + 1e-9;
  for (int k = -r; k <= r; ++k) {
    for (int j = -r; j <= r; ++j) {
      for (int i = -r; i <= r; ++i) {
        if (i * i + j * j + k * k <= r2) inflation_ball_.emplace_back(i, j, k);
      }
    }
  }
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
  const double up = std::max(options_.max_height_difference_m, options_.near_range_m);
  const Eigen::Vector3d extent(Reach(), Reach(), up);
  const Eigen::Vector3i from = spec.VoxelOf(position_m - extent).cwiseMax(0);
  const Eigen::Vector3i to =
      spec.VoxelOf(position_m + extent).cwiseMin(spec.dims - Eigen::Vector3i::Ones());
  for (int k = from.z(); k <= to.z(); ++k) {
    for (int j = from.y(); j <= to.y(); ++j) {
      for (int i = from.x(); i <= to.x(); ++i) {
        const Eigen::Vector3i v(i, j, k);
        const int64_t index = spec.Index(v);
        if (seen_[index] || !InView(spec.Centre(v) - position_m, heading)) continue;
        seen_[index] = 1;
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
  // The hidden voxels whose x lies within reach (hidden_ is sorted by x).
  const double reach = Reach();
  const int x_lo = spec.VoxelOf(position_m - Eigen::Vector3d(reach, 0, 0)).x() - 1;
  const int x_hi = spec.VoxelOf(position_m + Eigen::Vector3d(reach, 0, 0)).x() + 1;
  const auto first = std::lower_bound(hidden_.begin(), hidden_.end(), x_lo,
                                      [](const Eigen::Vector3i& v, int x) { return v.x() < x; });
  const auto last = std::upper_bound(first, hidden_.end(), x_hi,
                                     [](int x, const Eigen::Vector3i& v) { return x < v.x(); });
  size_t kept = static_cast<size_t>(first - hidden_.begin());
  for (size_t n = kept; n < static_cast<size_t>(last - hidden_.begin()); ++n) {
    const Eigen::Vector3i v = hidden_[n];
    if (!InView(spec.Centre(v) - position_m, heading)) {
      hidden_[kept++] = v;
      continue;
    }
    ++update.revealed_voxels;
    for (const Eigen::Vector3i& offset : inflation_ball_) {
      const Eigen::Vector3i w = v + offset;
      if (!spec.Contains(w) || known_.IsOccupied(w)) continue;
      known_.SetOccupied(w);
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w + Eigen::Vector3i::Ones());
    }
  }
  hidden_.erase(hidden_.begin() + static_cast<std::ptrdiff_t>(kept), last);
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
