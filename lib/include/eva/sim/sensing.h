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
// Space not yet sensed is free to the planner, as in the original.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "eva/map/esdf.h"
#include "eva/map/occupancy_grid.h"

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

  bool IsValid(std::string* error) const;
};

struct SensingUpdate {
  int64_t revealed_voxels = 0;  // True obstacle voxels seen for the first time.
  bool map_changed = false;     // The known (inflated) map gained voxels.
  double update_ms = 0.0;       // Sensing and ESDF update.
};

class Sensor {
 public:
  // Keeps a copy of the true map. Throws eva::Error for invalid options.
  Sensor(const OccupancyGrid& true_map, const SensingOptions& options);

  // Senses from `position_m` looking along `heading_rad` (about z). In full
  // mode nothing changes after construction.
  SensingUpdate Sense(const Eigen::Vector3d& position_m, double heading_rad);

  const OccupancyGrid& known_map() const { return known_; }
  const Esdf& known_esdf() const { return esdf_; }
  int64_t unrevealed_voxels() const { return static_cast<int64_t>(hidden_.size()); }

 private:
  SensingOptions options_;
  OccupancyGrid known_;
  Esdf esdf_;
  std::vector<int64_t> hidden_;                  // True obstacle voxels not yet seen.
  std::vector<Eigen::Vector3i> inflation_ball_;  // Offsets within the inflation radius.
  std::vector<float> scratch_;                   // The ESDF update's buffer.
};

}  // namespace eva
