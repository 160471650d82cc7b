#include "eva/plan/low_level_mpc.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "ceres_cost.h"
#include "collision_residual.h"
#include "eva/common/enum_names.h"
#include "eva/common/error.h"
#include "eva/solve/sparse_levenberg_marquardt.h"
#include "similarity_residual.h"
#include "smoothness_residual.h"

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
// The sum r^2 of one residual block on the knots `knots` at p.
template <typename Term, int kKnots = internal::kBlocksOf<Term>>
double BlockCost(const Term& term, const int (&knots)[kKnots],
                 const std::vector<Eigen::Vector3d>& p) {
  const double* parameters[kKnots];
  for (int b = 0; b < kKnots; ++b) parameters[b] = p[knots[b]].data();
  Eigen::Matrix<double, internal::kResidualsOf<Term>, 1> r;
  term.Evaluate(parameters, r.data(), nullptr);
  return r.squaredNorm();
}

// The terms at positions p, block by block (the order of the residual
// blocks both solvers are given).
LowLevelCosts EvaluateLowLevel(const LowLevelTerms& terms, const std::vector<Eigen::Vector3d>& p) {
  const int m = terms.stages();
  LowLevelCosts c;
  for (int i = 1; i <= m; ++i) {
    const int stage[1] = {i};
    c.similarity += BlockCost(terms.similarity[i - 1], stage, p);
    c.collision += BlockCost(terms.collision, stage, p);
  }
  for (int k = 1; k <= m - 1; ++k) {
    const int pair[3] = {k - 1, k, k + 1};
    c.smoothness += BlockCost(terms.smoothness, pair, p);
  }
  return c;
}

// The summary of a solve that ended at p: the solver's iterations and
// termination, its costs 1/2 sum r^2 doubled into the paper's units, and
// the terms' shares at p by one pass over the blocks (Ceres' own would take
// one per term).
void Summarize(const LowLevelTerms& terms, const std::vector<Eigen::Vector3d>& p, int iterations,
               double initial_half_cost, double final_half_cost, const std::string& termination,
               LowLevelMpcSummary* s) {
  s->iterations = iterations;
  s->initial_cost = 2.0 * initial_half_cost;
  s->final_cost = 2.0 * final_half_cost;
  const LowLevelCosts costs = EvaluateLowLevel(terms, p);
  s->similarity_cost = costs.similarity;
  s->collision_cost = costs.collision;
  s->smoothness_cost = costs.smoothness;
  s->termination = termination;
  s->converged = termination == "CONVERGENCE";
}

// Ceres' Levenberg-Marquardt with sparse normal Cholesky (eva's oracle).
void SolveWithCeres(const LowLevelTerms& terms, const LowLevelMpcOptions& options,
                    std::vector<Eigen::Vector3d>* positions, LowLevelMpcSummary* summary) {
  std::vector<Eigen::Vector3d>& p = *positions;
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
  Summarize(terms, p, static_cast<int>(result.iterations.size()) - 1, result.initial_cost,
            result.final_cost, ceres::TerminationTypeToString(result.termination_type), summary);
}

// The residual blocks as eva's Levenberg-Marquardt takes them, in the order
// SolveWithCeres adds them: stage i's similarity and collision blocks, then
// the smoothness blocks. The collision blocks of a pass read the field at
// every stage, queried in one batch before the pass (EvaluateMany, the same
// samples to the bit); a block at another point or limit than its batched
// sample's queries the field itself.
class LowLevelResiduals final : public internal::LmResiduals {
 public:
  explicit LowLevelResiduals(const LowLevelTerms& terms)
      : terms_(terms), positions_m_(terms.stages()), samples_(terms.stages()) {}

  void BeginPass(double const* const* parameters, bool jacobians) const override {
    const int m = terms_.stages();
    for (int i = 1; i <= m; ++i)
      positions_m_[i - 1] = Eigen::Map<const Eigen::Vector3d>(parameters[i]);
    limit_m_ = terms_.collision.QueryLimitM(jacobians);
    terms_.collision.field().EvaluateMany(positions_m_.data(), m, limit_m_, samples_.data());
  }

  bool Evaluate(int block, double const* const* parameters, double* residuals,
                double** jacobians) const override {
    if (block >= 2 * terms_.stages()) {
      return terms_.smoothness.Evaluate(parameters, residuals, jacobians);
    }
    if (block % 2 == 0)
      return terms_.similarity[block / 2].Evaluate(parameters, residuals, jacobians);
    const int stage = block / 2;  // Stage i = stage + 1.
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    if (terms_.collision.QueryLimitM(want_jacobian) == limit_m_ &&
        Eigen::Map<const Eigen::Vector3d>(parameters[0]) == positions_m_[stage]) {
      return terms_.collision.EvaluateSample(samples_[stage], residuals, jacobians);
    }
    return terms_.collision.Evaluate(parameters, residuals, jacobians);
  }

 private:
  const LowLevelTerms& terms_;
  mutable std::vector<Eigen::Vector3d> positions_m_;  // Stage i's at i - 1, in the pass.
  mutable std::vector<DistanceSample> samples_;       // The field there.
  mutable double limit_m_ = std::nan("");             // Their derivatives' limit.
};

// eva's Levenberg-Marquardt: Ceres' arithmetic, without Ceres' problem and
// preprocessing (sparse_levenberg_marquardt.h), so the same solution to the
// bit.
void SolveWithEva(const LowLevelTerms& terms, const LowLevelMpcOptions& options,
                  std::vector<Eigen::Vector3d>* positions, LowLevelMpcSummary* summary) {
  const int m = terms.stages();
  std::vector<internal::LmResidualBlock> blocks;
  blocks.reserve(3 * m - 1);
  for (int i = 1; i <= m; ++i) {
    blocks.push_back({3, 1, {i, 0, 0}});
    blocks.push_back({1, 1, {i, 0, 0}});
  }
  for (int k = 1; k <= m - 1; ++k) blocks.push_back({3, 3, {k - 1, k, k + 1}});
  std::vector<bool> constant(positions->size(), false);
  constant[0] = true;
  internal::LmOptions lm;
  lm.max_iterations = options.max_iterations;
  lm.max_time_s = options.max_time_s;
  lm.function_tolerance = options.function_tolerance;
  const internal::LmSummary result =
      internal::MinimizeLikeCeres(blocks, LowLevelResiduals(terms), constant, lm, positions);
  Summarize(terms, *positions, result.iterations, result.initial_cost, result.final_cost,
            result.termination, summary);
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
