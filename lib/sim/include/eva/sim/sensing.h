// Sensor: what the planner knows of the map during a simulated flight.
//
// The true map is an OccupancyGrid of obstacles (not inflated). The planner
// sees the known map: the obstacles revealed so far, inflated by
// inflation_radius_m (as the map loader inflates a map), and its ESDF.
//   full:  everything is known from the start;
//   range: as the authors' simulator, an obstacle voxel is revealed when its
//          centre lies within range_m of the vehicle, in the front half-space
//          of its heading, and within max_height_difference_m of its height
//          (5 m tan 15 deg = 1.34 m there); no occlusion. Revealed voxels stay
//          known (they accumulate), and the ESDF is updated locally
//          (Esdf::UpdateAfterAddingObstacles), exact up to
//          esdf_update_radius_m, which must cover what the planner looks at
//          (the EASA distance, 2 m by default).
// Space not yet sensed is free to the planner, as in the original. With
// unknown_is_occupied (range mode), the local planner's field (local_map(),
// local_esdf()) treats space never seen as occupied: a voxel is seen when its
// centre is in the view above, or within near_range_m of the vehicle all
// around (its own surroundings; without them the unseen half-space behind
// the vehicle would touch it); that ball reveals obstacles too. The known
// map (what the reference's A* plans through, optimistically) is unchanged:
// a goal in unseen space stays reachable, while the local plan keeps to seen
// space and slows down at its frontier. The local field is updated with
// Esdf::UpdateAfterChange (seen space removes "obstacles"), exact up to
// esdf_update_radius_m as well.
//
// The world is a sparse map (sparse_occupancy.h) of any extent; the known
// and local maps and fields cover a window of it on its lattice: the whole
// map, or a window that moves with the vehicle (ShiftWindow). What was
// sensed stays known outside the window, and comes back when the window
// does (the sets of revealed and seen voxels are sparse and global). Where
// the window covers the whole map it never moves, and the sensor is the one
// of a dense map.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "eva/map/esdf.h"
#include "eva/map/occupancy_grid.h"
#include "eva/map/sparse_occupancy.h"

namespace eva {

enum class SensingMode { kFull, kRange };
// "full" or "range"; throws eva::Error otherwise.
SensingMode ParseSensingMode(const std::string& name);
std::string SensingModeName(SensingMode mode);

struct SensingOptions {
  SensingMode mode = SensingMode::kFull;
  double range_m = 5.0;
  double max_height_difference_m = 1.34;
  bool front_half_space = true;
  double period_s = 0.08;  // The authors' sensor runs at 12 Hz.
  double inflation_radius_m = 0.1;
  double esdf_update_radius_m = 2.0;  // The MPCC's EASA distance, its farthest look.
  bool unknown_is_occupied = false;   // For the local planner (range mode); see above.
  double near_range_m = 1.0;          // Seen all around, with unknown_is_occupied.

  bool IsValid(std::string* error) const;
};

struct SensingUpdate {
  int64_t revealed_voxels = 0;  // True obstacle voxels seen for the first time.
  bool map_changed = false;     // The known (inflated) map gained voxels.
  double update_ms = 0.0;       // Sensing and ESDF update.
};

class Sensor {
 public:
  // Over the whole of a dense true map (a copy of it is kept). Throws
  // eva::Error for invalid options.
  Sensor(const OccupancyGrid& true_map, const SensingOptions& options);
  // `true_map`, shared, with the fields covering `window` (a grid on the
  // map's lattice: its spec, or a part of it). Throws eva::Error for invalid
  // options or a window off the lattice.
  Sensor(std::shared_ptr<const SparseOccupancy> true_map, const GridSpec& window,
         const SensingOptions& options);

  // Senses from `position_m` looking along `heading_rad` (about z). In full
  // mode nothing changes after construction.
  SensingUpdate Sense(const Eigen::Vector3d& position_m, double heading_rad);
  // Moves the window by `offset` voxels: its maps and fields follow, filled
  // where the window enters from what is known there (full mode: the true
  // map; range mode: the obstacles revealed), exact below the update radius
  // (Esdf::ShiftWindow).
  void ShiftWindow(const Eigen::Vector3i& offset);

  const OccupancyGrid& known_map() const { return known_; }
  const Esdf& known_esdf() const { return esdf_; }
  // The local planner's map and field: the known ones, or with
  // unknown_is_occupied, the known obstacles and all unseen space.
  const OccupancyGrid& local_map() const { return separate_local() ? local_ : known_; }
  const Esdf& local_esdf() const { return separate_local() ? local_esdf_ : esdf_; }
  // With unknown_is_occupied: the window's voxels not seen yet.
  int64_t unseen_voxels() const { return unseen_voxels_; }
  // True obstacle voxels not revealed yet (range mode), in all the world.
  int64_t unrevealed_voxels() const { return true_obstacles_ - revealed_count_; }

 private:
  // The window's voxel v is the map's voxel v + offset_.
  Eigen::Vector3i ToMap(const Eigen::Vector3i& v) const { return v + offset_; }
  // Stamps the inflation of the map's obstacle voxel m into known_ (the
  // voxels the window holds); grows [lo, hi) by those newly occupied.
  void StampInflation(const Eigen::Vector3i& m, Eigen::Vector3i* lo, Eigen::Vector3i* hi);
  // The known map of the window box [lo, hi) (window voxels), from what is
  // known there and within the inflation radius of it.
  void FillKnown(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi);
  // The local map of [lo, hi) from the known map and what was seen.
  void FillLocal(const Eigen::Vector3i& lo, const Eigen::Vector3i& hi);

  SensingOptions options_;
  std::shared_ptr<const SparseOccupancy> true_;
  Eigen::Vector3i offset_ = Eigen::Vector3i::Zero();
  OccupancyGrid known_;
  Esdf esdf_;
  // Range mode: the true obstacle voxels seen, in all the world.
  SparseOccupancy revealed_;
  int64_t true_obstacles_ = 0, revealed_count_ = 0;
  std::vector<Eigen::Vector3i> inflation_ball_;  // Offsets within the inflation radius.
  std::vector<float> scratch_;                   // The ESDF update's buffer.

  bool separate_local() const {
    return options_.unknown_is_occupied && options_.mode == SensingMode::kRange;
  }
  // Marks what is in view from `position_m` as seen; returns the box of the
  // voxels seen for the first time ([lo, hi), empty when none).
  void MarkSeen(const Eigen::Vector3d& position_m, const Eigen::Vector2d& heading,
                Eigen::Vector3i* lo, Eigen::Vector3i* hi);
  bool InView(const Eigen::Vector3d& offset_m, const Eigen::Vector2d& heading) const;
  // The farthest InView reaches from the vehicle (m).
  double Reach() const {
    return std::max(options_.range_m, separate_local() ? options_.near_range_m : 0.0);
  }
  // With unknown_is_occupied: the window's voxels seen yet, and all the
  // world's (kept where the window leaves).
  std::vector<uint8_t> seen_;
  SparseOccupancy seen_world_;
  int64_t unseen_voxels_ = 0;
  OccupancyGrid local_;  // Known obstacles and unseen voxels.
  Esdf local_esdf_;
  std::vector<float> local_scratch_;
};

}  // namespace eva
