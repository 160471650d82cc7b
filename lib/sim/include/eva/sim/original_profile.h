// Profile `original`: the authors' released planner (ZJU-FAST-Lab/EVA-planner
// at 48eac1e), as the notes on it describe it (docs/original-planner.md
// summarizes them; the section numbers below are theirs), reproduced in
// eva's loop. Each rule and where it comes from:
//   progress   theta restarts every solve at the nearest reference sample +
//              0.4 s with zero rate and acceleration (1.2); a linear reward
//              of weight 0.001, value and gradient consistent, -w dt sum
//              v_theta (the released value has the other sign: 0.1, 1.3);
//              theta kept in [theta_0, T_ref + 1] and v_theta >= 0 by
//              quadratic hinges of weight 100, no upper limit on v_theta
//              (1.3 rows 5 and 8);
//   limits     per-axis quadratic hinges at +-3 m/s, +-6 m/s^2, +-8 m/s^3,
//              weight 100 (0.6, 1.3 rows 6 and 7);
//   EASA       (c - d1)^2 (|v| - v_min)^2 eta(beta) at |c| < d1 = 2 m, eta =
//              1 where |v| or |grad c| < 1e-3, NaN-free (1.3 row 3, 10.2);
//              the collision term at |c| < d0 = 0.5 m (1.3 row 4, 0.7);
//   field      trilinear, with the released code's diagonal finite-
//              difference "Hessian" (4.4; esdf_interpolator.h);
//   solving    the previous jerks reused unshifted, reset to 0, 0, 0 and 20
//              on a cold start (0.3, 1.6); at most 200 evaluations, no time
//              limit (1.5, 12.1); no cold restart of a stalled solve (eva's);
//   reference  optimal A* (the tie-breaker is 1: 5), guide points repeating
//              every vertex (5, step 3), replanned every 2 s (6.1); not
//              replanned when the plan enters an obstacle (eva's trigger);
//   goal       within 0.5 m, whatever the speed (6.5).
// Left as eva has them: the horizon of 40 steps (the released code has 39
// inputs), the plan feeding the plan as in the released code (6.3) with
// eva's reset when the vehicle is 1 m from the plan, the reference check
// when the map changes (the released code checks at 20 Hz, 9), and the
// Low-level MPC (the same weights; eva's solver converges where NLopt is
// truncated, 2).
#pragma once

#include "eva/sim/flight.h"

namespace eva {

// Sets the rules above on options holding the defaults.
void ApplyOriginalProfile(FlightOptions* options);

}  // namespace eva
