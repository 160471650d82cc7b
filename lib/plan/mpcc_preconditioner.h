// The High-level MPCC's preconditioner, internal to the planning layer.
//
// The minimizer (limited-memory BFGS) works on z = L^T x, x the free control
// points c_2 .. c_{N+1}, where P = L L^T is a fixed approximation of the
// objective's Hessian in x; there the problem is close to isotropic, and
// L-BFGS, which only learns 16 directions, converges in far fewer steps than
// on x or on the jerks. P is per channel (x, y, z, theta) and banded: the
// Gauss-Newton Hessian of the tracking term at unit sensitivity (theta's
// scaled by the reference's mean speed, |d rho / d theta|), of the progress
// term on theta, and of a nominal curvature of the jerk limit on every
// interval. That last one matters most: the cubic jerk penalty is stiff in
// control-point coordinates (a jerk is a third difference over dt^3), and
// without it the first steps land deep in the penalty. P does not depend on
// the state, so it is factored once per reference; applying L, L^T or their
// inverses costs O(N).
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "eva/plan/high_level_mpcc.h"

namespace eva::internal {

class MpccPreconditioner {
 public:
  // The curvature of the jerk limit assumed on every interval, in the
  // objective's units per (m/s^3)^2 (the cubic penalty w e^3 has curvature
  // 6 w e: 0.6 at w = 100 is an excess e of 1e-3 m/s^3). Chosen on the MPCC
  // benchmark's forests: 0.15 to 1 all converge in about as many
  // evaluations; 0.6 is the smallest tried at which eva ends at or below the
  // paper's formulation's cost in all eight configurations (0.3: seven).
  static constexpr double kNominalJerkCurvature = 0.6;

  // `reference_speed_mps`: the reference's mean |d rho / d theta| (clamped
  // below at 0.1 m/s).
  MpccPreconditioner(const HighLevelMpccOptions& options, double reference_speed_mps);

  // On 4 N values (the free control points in order, x, y, z, theta each):
  void MultiplyTransposed(double* x) const;  // x <- L^T x  (x to z).
  void SolveTransposed(double* z) const;     // z <- L^-T z (z to x).
  void Solve(double* g) const;               // g <- L^-1 g (a gradient in x to one in z).

  // P for one channel (0-2: x, y, z; 3: theta), dense: what the constructor
  // factors.
  static Eigen::MatrixXd ChannelMatrix(const HighLevelMpccOptions& options,
                                       double reference_speed_mps, int channel);

 private:
  static constexpr int kBand = 3;  // Sub-diagonals of L (a jerk spans four control points).
  int n_;
  // factor_[k][j]: L(k, k - j) for the four channels, j = 0 .. kBand.
  std::vector<std::array<Eigen::Vector4d, kBand + 1>> factor_;
  std::vector<Eigen::Vector4d> inverse_diagonal_;  // 1 / L(k, k): products, not divisions.
};

}  // namespace eva::internal
