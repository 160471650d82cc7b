#include "eva/plan/low_level_mpc.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "eva/common/enum_names.h"
#include "eva/common/error.h"
#include "plan/banded_cholesky.h"
#include "plan/ceres_cost.h"
#include "plan/collision_residual.h"
#include "plan/similarity_residual.h"
#include "plan/smoothness_residual.h"

namespace eva {
namespace {
constexpr EnumName<LowLevelMpcSolver> kSolverNames[] = {{LowLevelMpcSolver::kEva, "eva"},
                                                        {LowLevelMpcSolver::kCeres, "ceres"}};
}  // namespace

LowLevelMpcSolver ParseLowLevelMpcSolver(const std::string& name) {
  return ParseEnum(kSolverNames, name, "Low-level MPC solver");
}
std::string LowLevelMpcSolverName(LowLevelMpcSolver solver) { return NameOf(kSolverNames, solver); }

bool LowLevelMpcOptions::IsValid(std::string* error) const {
  std::string e;
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    e = "dt must be positive";
  else if (!non_negative(similarity_weight) || !non_negative(collision_weight) ||
           !non_negative(smoothness_weight))
    e = "weights must be zero or positive";
  else if (!std::isfinite(collision_threshold_m))
    e = "collision threshold must be finite";
  else if (max_iterations <= 0)
    e = "max iterations must be positive";
  else if (!(max_time_s > 0.0))
    e = "max time must be positive";
  if (e.empty()) return true;
  if (error != nullptr) *error = "Low-level MPC: " + e;
  return false;
}

std::string LowLevelMpcSummary::BriefReport() const {
  std::ostringstream s;
  s.precision(4);
  s << "Low-level MPC: M = " << horizon << ", " << iterations << " iterations, cost "
    << initial_cost << " -> " << final_cost << " (similarity " << similarity_cost << ", collision "
    << collision_cost << ", smoothness " << smoothness_cost << "), " << solve_ms << " ms, "
    << termination;
  return s.str();
}

namespace {

// The residual blocks of the Low-level MPC over p_0 .. p_M: one definition
// of every term for both solvers. Stage i (1 .. M) has a similarity block
// (its own guide point) and a collision block on p_i; input pair k
// (1 .. M - 1) a smoothness block on p_{k-1}, p_k, p_{k+1}. The collision and
// smoothness terms are the same at every stage: one object each.
struct LowLevelTerms {
  LowLevelTerms(const EsdfInterpolator& esdf, const std::vector<Eigen::Vector3d>& guide_points,
                const LowLevelMpcOptions& options)
      : collision(&esdf, options.collision_threshold_m, options.collision_weight),
        smoothness(options.dt_s, options.smoothness_weight) {
    similarity.reserve(guide_points.size());
    for (size_t i = 1; i < guide_points.size(); ++i) {
      similarity.emplace_back(guide_points[i], options.similarity_weight);
    }
  }
  int stages() const { return static_cast<int>(similarity.size()); }  // M.
  std::vector<internal::SimilarityResidual> similarity;               // Stage i at i - 1.
  internal::CollisionResidual collision;
  internal::SmoothnessResidual smoothness;
};

// The terms of the Low-level MPC in the paper's units (sum r^2).
struct LowLevelCosts {
  double similarity = 0.0, collision = 0.0, smoothness = 0.0;
  double total() const { return similarity + collision + smoothness; }
};
// The unknowns are p_1 .. p_M (unknown 3 (i - 1) + axis); the blocks reach
// two knots apart, and the smoothness Jacobians are multiples of the
// identity, so J^T J vanishes beyond 6 of its diagonal.
constexpr int kHalfBandwidth = 6;

// Evaluates one residual block on the knots `knots` (p_0 is fixed) at p and
// returns its sum r^2; when `gradient` is not null, also adds the block's
// J^T r to `gradient` and its J^T J (lower band) to `normal`.
template <typename Term, int kKnots = internal::kBlocksOf<Term>>
double AddBlock(const Term& term, const int (&knots)[kKnots], const std::vector<Eigen::Vector3d>& p,
                Eigen::VectorXd* gradient, internal::BandedCholesky* normal) {
  constexpr int kResiduals = internal::kResidualsOf<Term>;
  using Jacobian = Eigen::Matrix<double, kResiduals, 3, Eigen::RowMajor>;
  const double* parameters[kKnots];
  Jacobian jacobian[kKnots];
  double* jacobians[kKnots];
  for (int b = 0; b < kKnots; ++b) {
    parameters[b] = p[knots[b]].data();
    jacobians[b] = knots[b] == 0 ? nullptr : jacobian[b].data();
  }
  Eigen::Matrix<double, kResiduals, 1> r;
  term.Evaluate(parameters, r.data(), gradient != nullptr ? jacobians : nullptr);
  if (gradient == nullptr) return r.squaredNorm();
  for (int b = 0; b < kKnots; ++b) {
    if (knots[b] == 0) continue;
    const int row = 3 * (knots[b] - 1);
    gradient->segment<3>(row) += jacobian[b].transpose() * r;
    for (int c = 0; c < kKnots; ++c) {
      if (knots[c] == 0 || knots[c] > knots[b]) continue;
      const Eigen::Matrix3d block = jacobian[b].transpose() * jacobian[c];
      const int col = 3 * (knots[c] - 1);
      for (int x = 0; x < 3; ++x) {
        for (int y = 0; y < 3; ++y) {
          const int i = row + x, j = col + y;
          if (j > i || block(x, y) == 0.0) continue;  // The upper triangle, or nothing to add.
          if (i - j > kHalfBandwidth) throw Error("Low-level MPC: J^T J is wider than its band");
          normal->Add(i, j, block(x, y));
        }
      }
    }
  }
  return r.squaredNorm();
}

// The terms at positions p (p[0] fixed) and, when `gradient` is not null,
// the gradient J^T r and the Gauss-Newton matrix J^T J of 1/2 sum r^2 over
// p_1 .. p_M.
LowLevelCosts EvaluateLowLevel(const LowLevelTerms& terms, const std::vector<Eigen::Vector3d>& p,
                               Eigen::VectorXd* gradient, internal::BandedCholesky* normal) {
  const int m = terms.stages();
  if (gradient != nullptr) {
    gradient->setZero(3 * m);
    normal->SetZero();
  }
  LowLevelCosts c;
  for (int i = 1; i <= m; ++i) {
    const int stage[1] = {i};
    c.similarity += AddBlock(terms.similarity[i - 1], stage, p, gradient, normal);
    c.collision += AddBlock(terms.collision, stage, p, gradient, normal);
  }
  for (int k = 1; k <= m - 1; ++k) {
    const int pair[3] = {k - 1, k, k + 1};
    c.smoothness += AddBlock(terms.smoothness, pair, p, gradient, normal);
  }
  return c;
}

// Ceres' Levenberg-Marquardt with sparse normal Cholesky (the default, and
// eva's oracle).
void SolveWithCeres(const LowLevelTerms& terms, const LowLevelMpcOptions& options,
                    std::vector<Eigen::Vector3d>* positions, LowLevelMpcSummary* summary) {
  std::vector<Eigen::Vector3d>& p = *positions;
  LowLevelMpcSummary& s = *summary;
  const int m = terms.stages();
  ceres::Problem problem;
  for (auto& pi : p) problem.AddParameterBlock(pi.data(), 3);
  problem.SetParameterBlockConstant(p[0].data());
  // Copies of the terms, which the problem owns.
  const auto cost = [](const auto& term) { return new internal::CeresCost(term); };
  for (int i = 1; i <= m; ++i) {
    problem.AddResidualBlock(cost(terms.similarity[i - 1]), nullptr, p[i].data());
    problem.AddResidualBlock(cost(terms.collision), nullptr, p[i].data());
  }
  for (int i = 1; i <= m - 1; ++i) {
    problem.AddResidualBlock(cost(terms.smoothness), nullptr, p[i - 1].data(), p[i].data(),
                             p[i + 1].data());
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.max_num_iterations = options.max_iterations;
  solver.max_solver_time_in_seconds = options.max_time_s;
  solver.function_tolerance = options.function_tolerance;
  solver.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary result;
  ceres::Solve(solver, &problem, &result);
  s.iterations = static_cast<int>(result.iterations.size()) - 1;
  s.initial_cost = 2.0 * result.initial_cost;
  s.final_cost = 2.0 * result.final_cost;
  // The terms' shares by the same evaluation as eva's solver (one pass over
  // the blocks; Ceres' own would take one per term).
  const LowLevelCosts costs = EvaluateLowLevel(terms, p, nullptr, nullptr);
  s.similarity_cost = costs.similarity;
  s.collision_cost = costs.collision;
  s.smoothness_cost = costs.smoothness;
  s.converged = result.termination_type == ceres::CONVERGENCE;
  s.termination = ceres::TerminationTypeToString(result.termination_type);
}

// eva's Levenberg-Marquardt on the banded normal equations, by Ceres' rules
// for its defaults (initial trust region radius 1e4, regularization
// diag(J^T J) / radius with the diagonal clamped to [1e-6, 1e32], steps kept
// when they achieve 1e-3 of the model's decrease, the radius grown by 1 /
// max(1/3, 1 - (2 rho - 1)^3) or cut by a doubling factor, and its function,
// gradient (1e-10) and parameter (1e-8) tolerances), at O(M) a step.
void SolveWithEva(const LowLevelTerms& terms, const LowLevelMpcOptions& options,
                  std::vector<Eigen::Vector3d>* positions, LowLevelMpcSummary* summary) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::vector<Eigen::Vector3d>& p = *positions;
  LowLevelMpcSummary& s = *summary;
  const int n = 3 * (static_cast<int>(p.size()) - 1);
  Eigen::VectorXd gradient(n), step(n);
  internal::BandedCholesky normal(n, kHalfBandwidth);
  LowLevelCosts costs = EvaluateLowLevel(terms, p, &gradient, &normal);
  s.initial_cost = costs.total();
  double radius = 1e4, decrease_factor = 2.0;
  std::vector<Eigen::Vector3d> candidate = p;
  s.termination = "NO_CONVERGENCE (maximum iterations)";
  while (true) {
    if (gradient.lpNorm<Eigen::Infinity>() <= 1e-10) {
      s.converged = true;
      s.termination = "CONVERGENCE (gradient tolerance)";
      break;
    }
    if (s.iterations >= options.max_iterations) break;
    if (elapsed_s() > options.max_time_s) {
      s.termination = "NO_CONVERGENCE (time limit)";
      break;
    }
    internal::BandedCholesky system = normal;
    for (int j = 0; j < n; ++j) system.Add(j, j, std::clamp(normal.At(j, j), 1e-6, 1e32) / radius);
    step = -gradient;
    const bool solved = system.Factor();
    if (solved) system.Solve(&step);
    // The decrease of 1/2 |r + J step|^2 from 1/2 |r|^2.
    const double model_decrease =
        solved ? -(gradient.dot(step) + 0.5 * normal.QuadraticForm(step)) : 0.0;
    if (solved && model_decrease > 0.0) {
      // As Ceres: both tolerances are checked on the candidate, before it is
      // accepted, and end the solve at the current point.
      double x_norm2 = 0.0;
      for (size_t i = 1; i < p.size(); ++i) x_norm2 += p[i].squaredNorm();
      if (step.norm() <= 1e-8 * (std::sqrt(x_norm2) + 1e-8)) {
        s.converged = true;
        s.termination = "CONVERGENCE (parameter tolerance)";
        break;
      }
      for (size_t i = 1; i < p.size(); ++i) {
        candidate[i] = p[i] + step.segment<3>(3 * (static_cast<int>(i) - 1));
      }
      const LowLevelCosts next = EvaluateLowLevel(terms, candidate, nullptr, nullptr);
      const double decrease = 0.5 * (costs.total() - next.total());
      if (std::abs(decrease) <= options.function_tolerance * 0.5 * costs.total()) {
        s.converged = true;
        s.termination = "CONVERGENCE (function tolerance)";
        break;
      }
      const double rho = decrease / model_decrease;
      ++s.iterations;
      if (rho > 1e-3) {
        p.swap(candidate);  // The candidate's points are all rewritten before use.
        costs = EvaluateLowLevel(terms, p, &gradient, &normal);
        radius = std::min(1e16, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3)));
        decrease_factor = 2.0;
        continue;
      }
    } else {
      ++s.iterations;
    }
    radius /= decrease_factor;
    decrease_factor *= 2.0;
    if (radius < 1e-32) {
      s.termination = "FAILURE (trust region radius below 1e-32)";
      break;
    }
  }
  s.final_cost = costs.total();
  s.similarity_cost = costs.similarity;
  s.collision_cost = costs.collision;
  s.smoothness_cost = costs.smoothness;
}
}  // namespace

ReferenceTrajectory SolveLowLevelMpc(const EsdfInterpolator& esdf,
                                     const std::vector<Eigen::Vector3d>& guide_points,
                                     const LowLevelMpcOptions& options, LowLevelMpcSummary* summary,
                                     const std::vector<Eigen::Vector3d>* initial_guess) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  if (guide_points.empty()) throw Error("Low-level MPC: no guide points");
  for (const auto& g : guide_points) {
    if (!g.allFinite()) throw Error("Low-level MPC: a guide point is not finite");
  }
  const auto t0 = std::chrono::steady_clock::now();
  const int m = static_cast<int>(guide_points.size()) - 1;
  if (initial_guess != nullptr && initial_guess->size() != guide_points.size()) {
    throw Error("Low-level MPC: the initial guess has " + std::to_string(initial_guess->size()) +
                " points for " + std::to_string(guide_points.size()) + " guide points");
  }
  std::vector<Eigen::Vector3d> p = initial_guess != nullptr ? *initial_guess : guide_points;
  p[0] = guide_points[0];
  for (const auto& q : p) {
    if (!q.allFinite()) throw Error("Low-level MPC: a point of the initial guess is not finite");
  }
  LowLevelMpcSummary s;
  s.horizon = m;

  if (m >= 1) {
    const LowLevelTerms terms(esdf, guide_points, options);
    if (options.solver == LowLevelMpcSolver::kEva) {
      SolveWithEva(terms, options, &p, &s);
    } else {
      SolveWithCeres(terms, options, &p, &s);
    }
  } else {
    s.converged = true;
    s.termination = "CONVERGENCE (a single point)";
  }
  s.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (summary != nullptr) *summary = s;
  return ReferenceTrajectory(std::move(p), options.dt_s);
}

}  // namespace eva
