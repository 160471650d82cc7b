// The Low-level MPC (paper Sec. IV-C): turns guide points g_0 .. g_M into a
// smooth, obstacle-free reference trajectory rho(theta).
//
// First-order model per axis (state p, input velocity u, step dt; Table I),
// horizon M = number of guide points - 1, p_0 = g_0 fixed. Objective
//   min  kappa_1 J_s + kappa_2 J_c + kappa_3 J_u
//   J_s = sum_{i=1..M} |p_i - g_i|^2,  J_c = sum_{i=1..M} F_c(c(p_i)),
//   J_u = sum_{i=1..M-1} |u_{i+1} - u_i|^2,
// with F_c the hinge of eq. (Fc) on the interpolated ESDF, over the
// positions p_1 .. p_M, which span exactly the paper's input space (u_i =
// (p_i - p_{i-1}) / dt) and make every residual local: J^T J is banded (its
// off-diagonal 3 x 3 blocks reach two knots). One residual class per term,
// with analytic Jacobians. Solved by Levenberg-Marquardt: Ceres 2.1's, with
// sparse normal Cholesky, either as eva's reimplementation of its
// arithmetic (the default: the same floating-point operations in the same
// order, so the same references to the bit, without Ceres' problem and
// preprocessing; lib/plan/sparse_levenberg_marquardt.h) or by calling Ceres
// itself (the oracle the tests compare with). Initial guess: p_i = g_i
// unless one is given.
//
// Defaults are the paper's weights as the authors' released configuration
// sets them: similarity 1, collision 2, smoothness 5, c_thr 0.7 m, dt 0.05 s.
#pragma once

#include <string>
#include <vector>

#include "eva/map/esdf_interpolator.h"
#include "eva/plan/reference_trajectory.h"

namespace eva {

// eva's Levenberg-Marquardt or Ceres' (see above). "eva", "ceres".
enum class LowLevelMpcSolver { kCeres, kEva };
LowLevelMpcSolver ParseLowLevelMpcSolver(const std::string& name);
std::string LowLevelMpcSolverName(LowLevelMpcSolver solver);

struct LowLevelMpcOptions {
  double dt_s = 0.05;                  // Model step (s).
  double similarity_weight = 1.0;      // kappa_1.
  double collision_weight = 2.0;       // kappa_2.
  double smoothness_weight = 5.0;      // kappa_3.
  double collision_threshold_m = 0.7;  // c_thr of F_c.
  int max_iterations = 100;            // Levenberg-Marquardt iterations.
  double max_time_s = 1.0;             // Solver time limit.
  double function_tolerance = 1e-6;    // Relative cost change that ends the solve.
  LowLevelMpcSolver solver = LowLevelMpcSolver::kEva;

  bool IsValid(std::string* error) const;
};

struct LowLevelMpcSummary {
  int horizon = 0;  // M.
  int iterations = 0;
  // Costs in the paper's units (the weighted sums kappa J, not Ceres' 1/2 r^2).
  double initial_cost = 0.0;
  double final_cost = 0.0;
  double similarity_cost = 0.0;  // kappa_1 J_s at the solution.
  double collision_cost = 0.0;   // kappa_2 J_c.
  double smoothness_cost = 0.0;  // kappa_3 J_u.
  std::string termination;       // CONVERGENCE, NO_CONVERGENCE or FAILURE, and why.
  bool converged = false;
  double solve_ms = 0.0;

  std::string BriefReport() const;
};

// `guide_points` holds at least one point. `initial_guess` (optional, the
// same size) warm-starts the solve instead of p_i = g_i; its first point is
// ignored (p_0 = g_0). Throws eva::Error for invalid options, non-finite
// points or a guess of the wrong size.
ReferenceTrajectory SolveLowLevelMpc(const EsdfInterpolator& esdf,
                                     const std::vector<Eigen::Vector3d>& guide_points,
                                     const LowLevelMpcOptions& options, LowLevelMpcSummary* summary,
                                     const std::vector<Eigen::Vector3d>* initial_guess = nullptr);

}  // namespace eva
