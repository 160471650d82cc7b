// IdealVehicle: follows the command exactly. Over a step it moves with the
// command's constant jerk from the commanded state, which is the plan's own
// motion (the plan is piecewise-constant jerk), so the flown trajectory is
// the planned one.
#pragma once

#include "eva/sim/vehicle.h"

namespace eva {

class IdealVehicle : public Vehicle {
 public:
  void Reset(const VehicleState& state) override { state_ = state; }
  void Step(const VehicleCommand& command, double duration_s) override;
  const VehicleState& state() const override { return state_; }

 private:
  VehicleState state_;
};

}  // namespace eva
