// Velocity and acceleration of a logged trajectory that has only positions:
// a smoothing differentiator.
//
// At each sample, a quadratic p(t) = c0 + c1 (t - t_i) + c2 (t - t_i)^2 is
// fitted by least squares to the positions within +-half_window_s of t_i
// (a Savitzky-Golay filter on non-uniform time stamps); v_i = c1 and
// a_i = 2 c2. Where the window holds fewer than `min_samples` samples (sparse
// logs, the ends), it is widened to the nearest `min_samples`. Exact for
// quadratic motion; on noisy positions, a wider window trades lag-free
// smoothing for resolution.
#pragma once

#include <vector>

#include "eva/log/trajectory.h"

namespace eva {

struct DifferentiatorOptions {
  double half_window_s = 0.05;  // 21 samples at 200 Hz, 11 at 100 Hz.
  int min_samples = 5;          // At least 3 (a quadratic has 3 coefficients).
  bool IsValid(std::string* error) const;
};

// Fills velocity (when !has_velocity) and acceleration (when
// !has_acceleration) and marks them "derived". Needs at least min_samples
// samples (throws eva::Error otherwise, or for invalid options).
//
// `breaks_s`: times at which the positions jump (an estimator's resets,
// each at the first sample after its jump): no window reaches across one,
// so a jump makes no spike in the derivatives. A piece between breaks that
// holds fewer than min_samples samples is fitted on all of them (3 at
// least); one of fewer than 3 takes its window as if there were no break.
void DifferentiateTrajectory(Trajectory* trajectory, const DifferentiatorOptions& options = {},
                             const std::vector<double>& breaks_s = {});

}  // namespace eva
