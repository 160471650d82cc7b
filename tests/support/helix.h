// A helical flight with its derivatives, for the tests of the log layer and
// those above it.
#pragma once

#include <cmath>

#include "eva/log/trajectory.h"

namespace eva::test {

// A helix of n samples from t = 1.5 s at 100 Hz, with velocity,
// acceleration and yaw along it.
inline Trajectory Helix(int n) {
  Trajectory t;
  t.has_velocity = t.has_acceleration = t.has_orientation = true;
  for (int i = 0; i < n; ++i) {
    TrajectorySample s;
    s.t_s = 1.5 + 0.01 * i;
    const double w = 1.3;
    s.position_m = {std::cos(w * s.t_s), std::sin(w * s.t_s), 0.2 * s.t_s};
    s.velocity_mps = {-w * std::sin(w * s.t_s), w * std::cos(w * s.t_s), 0.2};
    s.acceleration_mps2 = {-w * w * std::cos(w * s.t_s), -w * w * std::sin(w * s.t_s), 0.0};
    s.orientation = OrientationFromYaw(w * s.t_s + M_PI / 2);
    t.samples.push_back(s);
  }
  return t;
}

}  // namespace eva::test
