#include "eva/plan/low_level_mpc.h"

#include <ceres/ceres.h>

#include <chrono>
#include <cmath>
#include <sstream>

#include "eva/common/error.h"
#include "plan/collision_residual.h"
#include "plan/similarity_residual.h"
#include "plan/smoothness_residual.h"
#include "plan/term_cost.h"

namespace eva {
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
    ceres::Problem problem;
    for (auto& pi : p) problem.AddParameterBlock(pi.data(), 3);
    problem.SetParameterBlockConstant(p[0].data());
    std::vector<ceres::ResidualBlockId> similarity, collision, smoothness;
    for (int i = 1; i <= m; ++i) {
      similarity.push_back(problem.AddResidualBlock(
          new internal::SimilarityResidual(guide_points[i], options.similarity_weight), nullptr,
          p[i].data()));
      collision.push_back(problem.AddResidualBlock(
          new internal::CollisionResidual(&esdf, options.collision_threshold_m,
                                          options.collision_weight),
          nullptr, p[i].data()));
    }
    for (int i = 1; i <= m - 1; ++i) {
      smoothness.push_back(problem.AddResidualBlock(
          new internal::SmoothnessResidual(options.dt_s, options.smoothness_weight), nullptr,
          p[i - 1].data(), p[i].data(), p[i + 1].data()));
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
    s.similarity_cost = internal::TermCost(&problem, similarity);
    s.collision_cost = internal::TermCost(&problem, collision);
    s.smoothness_cost = internal::TermCost(&problem, smoothness);
    s.converged = result.termination_type == ceres::CONVERGENCE;
    s.termination = ceres::TerminationTypeToString(result.termination_type);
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
