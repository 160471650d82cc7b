// The collision hinge of the paper, eq. (Fc):
//   F_c(c) = (c - c_thr)^2 if c < c_thr, else 0,
// as a least-squares residual r = max(0, c_thr - c), so that r^2 = F_c, with
// dr/dc = -1 where it is active and 0 elsewhere (r^2 is C1 at c = c_thr).
// Internal to the planning layer; shared by the Low-level MPC's collision
// term and, later, the High-level MPCC's collision and EASA terms.
#pragma once

namespace eva::internal {

struct HingeValue {
  double residual;    // max(0, c_thr - c), metres.
  double derivative;  // d residual / d c.
};

// With `absolute_gate` (the original planner's |c| < c_thr, notes on the
// released code 0.7), no penalty either deeper than -c_thr inside an
// obstacle.
inline HingeValue CollisionHinge(double distance_m, double threshold_m,
                                 bool absolute_gate = false) {
  if (distance_m < threshold_m && !(absolute_gate && distance_m <= -threshold_m)) {
    return {threshold_m - distance_m, -1.0};
  }
  return {0.0, 0.0};
}

}  // namespace eva::internal
