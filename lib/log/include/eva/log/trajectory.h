// Trajectory: a flight as a time series of states, the one type that every
// log reader returns and every writer takes.
//
// Position is always present; velocity, acceleration and orientation may be
// missing from a log (the has_* flags say which were read). Time is in
// seconds on the log's own clock (for EuRoC, nanoseconds since the epoch
// divided by 1e9: double keeps them to about 0.2 us). Samples are strictly
// increasing in time.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace eva {

struct TrajectorySample {
  double t_s = 0.0;
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // Body to world.
};

struct Trajectory {
  std::vector<TrajectorySample> samples;
  bool has_velocity = false;
  bool has_acceleration = false;
  bool has_orientation = false;
  // How velocity and acceleration were obtained: "logged", "derived" (by
  // DifferentiateTrajectory), "planned" or "" when absent.
  std::string velocity_source, acceleration_source;

  bool empty() const { return samples.empty(); }
  size_t size() const { return samples.size(); }
  double duration_s() const { return empty() ? 0.0 : samples.back().t_s - samples.front().t_s; }
};

// Heading (rad, about world z) of an orientation: the yaw of its x axis.
double YawOf(const Eigen::Quaterniond& orientation);
// The rotation about world z by `yaw_rad`.
Eigen::Quaterniond OrientationFromYaw(double yaw_rad);

}  // namespace eva
