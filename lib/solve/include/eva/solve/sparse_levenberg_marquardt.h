// SparseLevenbergMarquardt: Ceres 2.1's Levenberg-Marquardt, as ceres::Solve
// runs it with SPARSE_NORMAL_CHOLESKY, EIGEN_SPARSE, one thread and the
// other options at their defaults, reproduced operation for operation for
// problems whose parameter blocks are 3-vectors and whose residual blocks
// have 1 to 3 residuals on 1 to 3 parameter blocks. Internal to the
// planning layer.
//
// "Operation for operation" means the same floating-point operations in the
// same order, so the iterates, costs, iteration counts and terminations are
// Ceres' to the bit (the test solves with both and compares with ==):
// - the parameter blocks in Ceres' fill-reducing order (Eigen's AMD on the
//   block pattern of J^T J, as Ceres' preprocessor computes it), the fixed
//   blocks left out;
// - the Jacobian's columns scaled by 1 / (1 + |column|) of the first
//   Jacobian; the LM diagonal diag(J^T J) clamped to [1e-6, 1e32] over the
//   trust region radius (initially 1e4, at most 1e16);
// - J^T J + D^2 and J^T r summed block by block in Ceres' order, with its
//   small kernels' order of sums (each entry from 0.0, rows ascending);
// - Eigen's SimplicialLDLT factorization of that matrix in Ceres' storage
//   (simplicial_ldlt.h: its operations, the symbolic work done once);
// - the step's model decrease, its acceptance (relative decrease above
//   1e-3), the radius updates and the function, gradient (1e-10) and
//   parameter (1e-8) tolerances as Ceres' trust-region minimizer computes
//   them, including that the parameter tolerance is not met before the
//   first accepted step.
// Reductions over whole vectors use the Eigen expressions Ceres uses, so
// the translation unit must be compiled as Ceres is (x86-64 without AVX or
// FMA: no -march, no AVX2 clone). It does what Ceres does in a fraction of
// the time: no problem object, no preprocessing beyond the ordering, and
// J^T J assembled directly.
//
// Differences: the time limit counts from the call (Ceres' includes its
// preprocessing); it is checked where Ceres checks it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace eva::internal {

// One residual block: `residuals` (1-3) residuals on `num_parameters` (1-3)
// of the problem's parameter blocks, distinct, by index.
struct LmResidualBlock {
  int residuals = 0;
  int num_parameters = 0;
  std::array<int, 3> parameters{};
};

// The residuals of the blocks, as ceres::CostFunction::Evaluate: block
// `block` at `parameters` (one pointer per parameter block), its residuals
// and, when `jacobians` is not null, each Jacobian whose entry is not null
// (residuals x 3, row-major). False if it cannot be evaluated there.
// BeginPass is called before each pass over the blocks, with every
// parameter block's value in that pass (parameters[p] for each of the
// problem's parameter blocks p) and whether the pass wants the Jacobians:
// for residuals that compute what several blocks need at once. Nothing by
// default.
class LmResiduals {
 public:
  virtual ~LmResiduals() = default;
  virtual void BeginPass(double const* const* /*parameters*/, bool /*jacobians*/) const {}
  virtual bool Evaluate(int block, double const* const* parameters, double* residuals,
                        double** jacobians) const = 0;
};

struct LmOptions {
  int max_iterations = 50;           // Ceres' max_num_iterations.
  double max_time_s = 1e6;           // max_solver_time_in_seconds.
  double function_tolerance = 1e-6;  // Relative cost change that ends the solve.
};

struct LmSummary {
  int iterations = 0;         // Ceres' iterations.size() - 1.
  double initial_cost = 0.0;  // 1/2 sum r^2, as Ceres reports it (-1 if
  double final_cost = 0.0;    // the start cannot be evaluated).
  // Ceres' TerminationType by its name: CONVERGENCE, NO_CONVERGENCE or
  // FAILURE (then the parameters are left as they were).
  std::string termination;
  bool converged = false;  // CONVERGENCE.
};

// Minimizes 1/2 sum |r|^2 over the parameter blocks `x` not marked
// `constant` (x->size() flags), from x, and leaves the solution in x. Every
// block must have a parameter that is not constant; throws eva::Error
// otherwise, or for blocks of other sizes.
LmSummary MinimizeLikeCeres(const std::vector<LmResidualBlock>& blocks,
                            const LmResiduals& residuals, const std::vector<bool>& constant,
                            const LmOptions& options, std::vector<Eigen::Vector3d>* x);

}  // namespace eva::internal
