#include "eva/plan/jerk_bspline.h"

namespace eva {

KnotWeights::KnotWeights(double dt_s)
    : p{1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0},
      v{-0.5 / dt_s, 0.0, 0.5 / dt_s},
      a{1.0 / (dt_s * dt_s), -2.0 / (dt_s * dt_s), 1.0 / (dt_s * dt_s)} {}

std::array<double, 3> InitialControlPoints(const KnotState& s, double dt) {
  // Invert the knot formulas at i = 0: c_1 - c_{-1} = 2 dt v, c_{-1} + c_1 =
  // 2 c_0 + dt^2 a, and p = (c_{-1} + 4 c_0 + c_1) / 6 = c_0 + dt^2 a / 6.
  const double c0 = s.p - dt * dt * s.a / 6.0;
  const double half_a = 0.5 * dt * dt * s.a;
  return {c0 - dt * s.v + half_a, c0, c0 + dt * s.v + half_a};
}

KnotState KnotFromControlPoints(double c_prev, double c, double c_next, double dt) {
  return {(c_prev + 4.0 * c + c_next) / 6.0, (c_next - c_prev) / (2.0 * dt),
          (c_prev - 2.0 * c + c_next) / (dt * dt)};
}

double JerkFromControlPoints(double c_prev, double c, double c_next, double c_after, double dt) {
  return (c_after - 3.0 * c_next + 3.0 * c - c_prev) / (dt * dt * dt);
}

std::array<double, 4> JerkWeights(double dt) {
  const double dt3 = dt * dt * dt;
  return {-1.0 / dt3, 3.0 / dt3, -3.0 / dt3, 1.0 / dt3};
}

double NextControlPoint(double c_prev, double c, double c_next, double jerk, double dt) {
  return jerk * dt * dt * dt + 3.0 * c_next - 3.0 * c + c_prev;
}

}  // namespace eva
