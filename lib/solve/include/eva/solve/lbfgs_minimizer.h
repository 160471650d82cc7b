// Limited-memory BFGS with a strong-Wolfe line search, internal to the
// planning layer: the High-level MPCC's minimizer.
//
// The method is the textbook one (Nocedal & Wright, Numerical Optimization,
// 2nd ed.): the two-loop recursion of Alg. 7.4 with H0 = (s^T y / y^T y) I
// from the newest pair; the line search of Alg. 3.5 and 3.6, trial steps by
// safeguarded cubic interpolation (eq. 3.59), zoom trials kept a tenth of
// the bracket inside it. Its rules follow Ceres' GradientProblemSolver with
// LBFGS and a Wolfe line search, which eva used before: the same Wolfe
// constants (c1 1e-4, c2 0.9, expansion up to 10x, 20 trials), the same
// first trial step (1 / max|g| without curvature pairs, else eq. 3.60, at
// most 1), the same stopping tests (an iteration changing the cost by at most
// function_tolerance times the cost, the gradient's max norm at most
// gradient_tolerance, or a step at most parameter_tolerance relative to x).
//
// Why eva has its own, and how it compares with Ceres' (MinimizeWithCeres
// below, mpcc.minimizer: ceres): docs/design.md. Allocates only at the start.
#pragma once

#include <ceres/first_order_function.h>

#include <Eigen/Core>
#include <string>

namespace eva::internal {

// The newest `rank` curvature pairs (s, y) = (x_{k+1} - x_k, g_{k+1} - g_k)
// and the product with the inverse Hessian approximation they define.
class LbfgsMemory {
 public:
  LbfgsMemory(int num_parameters, int rank);

  int size() const { return count_; }
  void Clear() { count_ = 0; }
  // Keeps the pair when s^T y > 1e-10 |s| |y| (the update stays positive
  // definite), dropping the oldest beyond the rank. Returns whether it was
  // kept.
  template <class S, class Y>
  bool Add(const Eigen::MatrixBase<S>& s, const Eigen::MatrixBase<Y>& y);
  // d = -H g (-g when empty); d is resized to g's size and must not be g.
  void Direction(const Eigen::VectorXd& g, Eigen::VectorXd* d) const;

 private:
  int Column(int i) const { return (first_ + i) % static_cast<int>(s_.cols()); }
  bool Commit(int column);  // Keeps the pair written to `column` if its curvature allows.

  int rank_;
  Eigen::MatrixXd s_, y_;      // Pairs as columns: a ring of rank + 1 (one free).
  Eigen::VectorXd rho_;        // 1 / (s^T y) per column.
  Eigen::VectorXd y_squared_;  // y^T y per column.
  int first_ = 0, count_ = 0;
  mutable Eigen::VectorXd alpha_;  // Two-loop scratch, by age (0 the oldest pair).
};

struct LbfgsOptions {
  int rank = 16;  // Curvature pairs kept.
  int max_iterations = 200;
  // Evaluations of the function, line searches included (0: no limit): a
  // deterministic bound on the work, as NLopt's maxeval.
  int max_evaluations = 0;
  double max_time_s = 0.1;
  double function_tolerance = 1e-4;   // |f_k - f_{k+1}| <= tol |f_k| ends the solve.
  double gradient_tolerance = 1e-10;  // max_i |g_i| <= tol ends it.
  double parameter_tolerance = 1e-8;  // |x_k - x_{k+1}| <= tol (|x_k| + tol) ends it.
  double sufficient_decrease = 1e-4;  // Armijo's c1.
  double curvature = 0.9;             // The strong Wolfe condition's c2.
  double max_step_expansion = 10.0;   // Per trial while bracketing.
  int max_line_search_evaluations = 20;
};

enum class LbfgsTermination {
  kConverged,         // One of the three tolerances.
  kNoConvergence,     // The iteration, evaluation or time limit.
  kLineSearchFailed,  // No acceptable step, even along the steepest descent.
  kFailure,           // The function failed (or was not finite) at the start.
};

std::string ToString(LbfgsTermination termination);

struct LbfgsSummary {
  LbfgsTermination termination = LbfgsTermination::kFailure;
  std::string message;
  int iterations = 0;   // Accepted steps.
  int evaluations = 0;  // Of the function with its gradient.
  double initial_cost = 0.0, final_cost = 0.0;
};

// Minimizes `f` from `x` (f.NumParameters() values). A point where f returns
// false or a value that is not finite is a failed trial, never accepted. On
// return x is the best point found (the start if no step was accepted), and
// f was last evaluated there unless the last line search failed.
LbfgsSummary MinimizeLbfgs(const ceres::FirstOrderFunction& f, const LbfgsOptions& options,
                           double* x);

// The same minimization by Ceres' GradientProblemSolver (LBFGS with the
// approximate eigenvalue scaling, a Wolfe line search with cubic
// interpolation, the rank, constants and tolerances of `options`): the
// oracle MinimizeLbfgs follows. options.max_evaluations must be 0 (Ceres
// has no such limit). Its termination maps to eva's: convergence,
// no convergence (iterations or time), a failed line search (kLineSearchFailed)
// or a failure at the start (kFailure).
LbfgsSummary MinimizeWithCeres(const ceres::FirstOrderFunction& f, const LbfgsOptions& options,
                               double* x);

template <class S, class Y>
bool LbfgsMemory::Add(const Eigen::MatrixBase<S>& s, const Eigen::MatrixBase<Y>& y) {
  const int column = Column(count_);  // The free one.
  s_.col(column) = s;
  y_.col(column) = y;
  return Commit(column);
}

}  // namespace eva::internal
