// The High-level MPCC's model (paper Table I): per axis a triple integrator
// with piecewise-constant jerk on a uniform grid of step dt,
//   s_{i+1} = A_3 s_i + B_3 j_i,  s = (p, v, a),
//   A_3 = [1 dt dt^2/2; 0 1 dt; 0 0 1],  B_3 = (dt^3/6, dt^2/2, dt).
// Such a trajectory is exactly a uniform cubic B-spline on the same grid, so
// eva parameterizes the horizon by control points c_{-1}, c_0, ..., c_{N+1}
// instead of the jerks j_0 .. j_{N-1}: the knot state at t_i = i dt is
//   p_i = (c_{i-1} + 4 c_i + c_{i+1}) / 6,
//   v_i = (c_{i+1} - c_{i-1}) / (2 dt),
//   a_i = (c_{i-1} - 2 c_i + c_{i+1}) / dt^2,
// and the jerk on [t_i, t_{i+1}) is j_i = (c_{i+2} - 3 c_{i+1} + 3 c_i - c_{i-1}) / dt^3.
// The initial state fixes c_{-1}, c_0, c_1; the free control points c_2 ..
// c_{N+1} map one to one onto the jerks, so the solution space is the same,
// but each knot depends on three control points only (a banded Jacobian
// instead of the dense lower-triangular one of the condensed inputs).
#pragma once

#include <array>

namespace eva {

struct KnotState {
  double p = 0.0, v = 0.0, a = 0.0;
};

// d(p, v, a) / d(c_{i-1}, c_i, c_{i+1}): rows p, v, a.
struct KnotWeights {
  std::array<double, 3> p, v, a;
  explicit KnotWeights(double dt_s);
};

// The three control points c_{-1}, c_0, c_1 that the initial state fixes.
std::array<double, 3> InitialControlPoints(const KnotState& initial, double dt_s);

KnotState KnotFromControlPoints(double c_prev, double c, double c_next, double dt_s);

// The jerk on [t_i, t_{i+1}) from c_{i-1} .. c_{i+2}.
double JerkFromControlPoints(double c_prev, double c, double c_next, double c_after, double dt_s);
// d jerk / d(c_{i-1}, c_i, c_{i+1}, c_{i+2}): (-1, 3, -3, 1) / dt^3.
std::array<double, 4> JerkWeights(double dt_s);

// The next control point c_{i+2} that gives jerk j on [t_i, t_{i+1}).
double NextControlPoint(double c_prev, double c, double c_next, double jerk, double dt_s);

}  // namespace eva
