// TrajectoryMetrics: what a flight did, from its samples alone (and the map,
// for the clearance). Used for flown, planned and logged trajectories alike.
//   path_length_m        sum of the distances between consecutive positions;
//   mean_speed_mps       path length / duration;
//   max_speed_mps        of the samples' velocities (has_velocity) or of
//                        the finite differences of positions;
//   max_acceleration     of the samples' accelerations, when present;
//   jerk_integral        integral of |jerk|^2 dt (m^2/s^5), jerk by finite
//                        differences of consecutive accelerations;
//   min_clearance_m      the least ESDF at the sample positions (distance of
//                        the vehicle's centre to the nearest obstacle
//                        surface; negative inside), when a field is given.
#pragma once

#include <limits>

#include "eva/log/trajectory.h"
#include "eva/map/esdf_interpolator.h"

namespace eva {

struct TrajectoryMetrics {
  double duration_s = 0.0;
  double path_length_m = 0.0;
  double mean_speed_mps = 0.0;
  double max_speed_mps = 0.0;
  double max_acceleration_mps2 = 0.0;
  double jerk_integral = 0.0;
  double min_clearance_m = std::numeric_limits<double>::quiet_NaN();
};

TrajectoryMetrics ComputeTrajectoryMetrics(const Trajectory& trajectory,
                                           const EsdfInterpolator* field = nullptr);

}  // namespace eva
