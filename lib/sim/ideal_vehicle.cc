#include "eva/sim/ideal_vehicle.h"

#include "eva/log/trajectory.h"

namespace eva {

void IdealVehicle::Step(const VehicleCommand& c, double h) {
  state_.t_s += h;
  state_.position_m = c.position_m + c.velocity_mps * h + c.acceleration_mps2 * (h * h / 2.0) +
                      c.jerk_mps3 * (h * h * h / 6.0);
  state_.velocity_mps = c.velocity_mps + c.acceleration_mps2 * h + c.jerk_mps3 * (h * h / 2.0);
  state_.acceleration_mps2 = c.acceleration_mps2 + c.jerk_mps3 * h;
  state_.orientation = OrientationFromYaw(c.yaw_rad);
}

}  // namespace eva
