// Vehicle: what executes the plan in a simulated flight.
//
// Each control period the flight loop samples the plan at the current time
// into a VehicleCommand (position, velocity, acceleration, jerk and yaw) and
// calls Step(command, period); the vehicle advances its true state by that
// period. Implementations: IdealVehicle (ideal_vehicle.h) and
// QuadrotorVehicle (quadrotor_vehicle.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "eva/log/trajectory.h"

namespace eva {

// The vehicle's true state is a trajectory sample (time, position,
// velocity, acceleration, body-to-world orientation): one type, so the
// flown trajectory is the states themselves.
using VehicleState = TrajectorySample;

struct VehicleCommand {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d jerk_mps3 = Eigen::Vector3d::Zero();  // Held over the step.
  double yaw_rad = 0.0;
};

class Vehicle {
 public:
  virtual ~Vehicle() = default;
  // Places the vehicle at rest-or-moving `state` (attitude consistent with its
  // acceleration and the orientation's yaw).
  virtual void Reset(const VehicleState& state) = 0;
  // Advances the true state by duration_s (> 0) under `command`.
  virtual void Step(const VehicleCommand& command, double duration_s) = 0;
  virtual const VehicleState& state() const = 0;
};

}  // namespace eva
