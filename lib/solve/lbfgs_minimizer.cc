#include "eva/solve/lbfgs_minimizer.h"

#include <ceres/gradient_problem.h>
#include <ceres/gradient_problem_solver.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "eva/common/avx2_clone.h"

namespace eva::internal {

namespace {

// term(0) + ... + term(n - 1) in the order of Eigen 3.4's vectorized sum at
// two doubles a packet (Redux.h, the baseline x86-64 build's SSE2): lanes
// i mod 4 from the first four terms on, then (lane 0 + lane 2) and (lane 1 +
// lane 3), plus one more pair of terms when one is left, those two added,
// then the last term. The two-loop recursion used Eigen's dot(), norms and
// vector updates; with this order its floats stay the same to the bit while
// one pass over d does an update and the next dot product (two passes
// before), and the four lanes are independent sums that the compiler can run
// as one vector where AVX2 is there. LbfgsMinimizerTest checks it against
// Eigen's.
template <class Term>
[[gnu::always_inline]] inline double SumInEigenOrder(int n, Term term) {
  if (n < 2) return n == 0 ? 0.0 : term(0);
  const int quads_end = n / 4 * 4, pairs_end = n / 2 * 2;
  double sum;
  if (n < 4) {
    const double t0 = term(0);
    sum = t0 + term(1);
  } else {
    double l0 = term(0), l1 = term(1), l2 = term(2), l3 = term(3);
    for (int i = 4; i < quads_end; i += 4) {
      l0 += term(i);
      l1 += term(i + 1);
      l2 += term(i + 2);
      l3 += term(i + 3);
    }
    l0 += l2;
    l1 += l3;
    if (pairs_end > quads_end) {
      l0 += term(quads_end);
      l1 += term(quads_end + 1);
    }
    sum = l0 + l1;
  }
  for (int i = pairs_end; i < n; ++i) sum += term(i);
  return sum;
}

// d[i] = update(d[i], i) for every i, and returns w . d (the updated d).
template <class Update>
[[gnu::always_inline]] inline double UpdateThenDot(int n, double* __restrict d,
                                                   const double* __restrict w, Update update) {
  return SumInEigenOrder(n, [&](int i) {
    d[i] = update(d[i], i);
    return w[i] * d[i];
  });
}

}  // namespace

LbfgsMemory::LbfgsMemory(int num_parameters, int rank)
    : rank_(std::max(rank, 1)),
      s_(num_parameters, rank_ + 1),
      y_(num_parameters, rank_ + 1),
      rho_(rank_ + 1),
      y_squared_(rank_ + 1),
      alpha_(rank_ + 1) {}

bool LbfgsMemory::Commit(int column) {
  const double sy = s_.col(column).dot(y_.col(column));
  if (!(sy > 1e-10 * s_.col(column).norm() * y_.col(column).norm())) return false;
  rho_[column] = 1.0 / sy;
  const double* y = y_.col(column).data();
  y_squared_[column] =
      SumInEigenOrder(static_cast<int>(y_.rows()), [&](int i) { return y[i] * y[i]; });
  if (count_ == rank_) {
    first_ = Column(1);  // The oldest pair's column becomes the free one.
  } else {
    ++count_;
  }
  return true;
}

EVA_ALSO_FOR_AVX2 void LbfgsMemory::Direction(const Eigen::VectorXd& g,
                                              Eigen::VectorXd* d_out) const {
  const int n = static_cast<int>(g.size());
  d_out->resize(n);
  double* d = d_out->data();
  const double* g_in = g.data();
  if (count_ == 0) {
    for (int i = 0; i < n; ++i) d[i] = -g_in[i];
    return;
  }
  const auto s = [&](int i) { return s_.col(Column(i)).data(); };
  const auto y = [&](int i) { return y_.col(Column(i)).data(); };
  const auto rho = [&](int i) { return rho_[Column(i)]; };
  // q = g; from the newest pair down: alpha_i = rho_i s_i . q, q -= alpha_i y_i.
  double dot = UpdateThenDot(n, d, s(count_ - 1), [&](double, int j) { return g_in[j]; });
  for (int i = count_ - 1; i > 0; --i) {
    const double a = alpha_[i] = rho(i) * dot;
    const double* yi = y(i);
    dot = UpdateThenDot(n, d, s(i - 1), [&](double q, int j) { return q - a * yi[j]; });
  }
  // The last update, the scaling by gamma = s^T y / y^T y of the newest pair,
  // and y_0 . r for the second loop.
  const double a0 = alpha_[0] = rho(0) * dot;
  const double* y0 = y(0);
  const double scale = 1.0 / (rho(count_ - 1) * y_squared_[Column(count_ - 1)]);
  dot = UpdateThenDot(n, d, y0, [&](double q, int j) { return (q - a0 * y0[j]) * scale; });
  // From the oldest pair up: r += (alpha_i - rho_i y_i . r) s_i.
  for (int i = 0; i + 1 < count_; ++i) {
    const double b = alpha_[i] - rho(i) * dot;
    const double* si = s(i);
    dot = UpdateThenDot(n, d, y(i + 1), [&](double r, int j) { return r + b * si[j]; });
  }
  const double b = alpha_[count_ - 1] - rho(count_ - 1) * dot;
  const double* si = s(count_ - 1);
  for (int j = 0; j < n; ++j) d[j] = -(d[j] + b * si[j]);
}

std::string ToString(LbfgsTermination termination) {
  switch (termination) {
    case LbfgsTermination::kConverged:
      return "CONVERGENCE";
    case LbfgsTermination::kNoConvergence:
      return "NO_CONVERGENCE";
    case LbfgsTermination::kLineSearchFailed:
      return "LINE_SEARCH_FAILED";
    case LbfgsTermination::kFailure:
      break;
  }
  return "FAILURE";
}

namespace {

// phi(step) = f(x + step d) and its slope phi'(step) = g(x + step d)^T d.
struct Trial {
  double step = 0.0, cost = 0.0, slope = 0.0;
  bool ok = false;  // Evaluated and finite.
};

// The minimizer of the cubic through a and b (values and slopes), kept in
// [lo, hi]; the midpoint of [lo, hi] when there is none.
double CubicStep(const Trial& a, const Trial& b, double lo, double hi) {
  if (a.ok && b.ok && a.step != b.step) {
    const double d1 = a.slope + b.slope - 3.0 * (a.cost - b.cost) / (a.step - b.step);
    const double discriminant = d1 * d1 - a.slope * b.slope;
    if (discriminant >= 0.0) {
      const double d2 = std::copysign(std::sqrt(discriminant), b.step - a.step);
      const double t =
          b.step - (b.step - a.step) * (b.slope + d2 - d1) / (b.slope - a.slope + 2.0 * d2);
      if (std::isfinite(t)) return std::clamp(t, lo, hi);
    }
  }
  return 0.5 * (lo + hi);
}

// The strong-Wolfe line search along d from x (Nocedal & Wright Alg. 3.5 and
// 3.6). On success, x_new, g_new and *cost_new hold the accepted point and
// the function was last evaluated there.
class WolfeLineSearch {
 public:
  // At most max_evaluations trials.
  WolfeLineSearch(const ceres::FirstOrderFunction& f, const LbfgsOptions& options,
                  const Eigen::VectorXd& x, double cost, const Eigen::VectorXd& d, double slope,
                  int max_evaluations, int* evaluations)
      : f_(f),
        o_(options),
        x_(x),
        d_(d),
        start_{0.0, cost, slope, true},
        max_evaluations_(max_evaluations),
        evaluations_(evaluations) {}

  bool Search(double first_step, Eigen::VectorXd* x_new, Eigen::VectorXd* g_new, double* cost_new) {
    x_new_ = x_new;
    g_new_ = g_new;
    cost_new_ = cost_new;
    Trial previous = start_;
    double step = first_step;
    while (used_ < max_evaluations_) {
      const Trial t = Try(step);
      if (!SufficientDecrease(t) || (previous.step > 0.0 && t.cost >= previous.cost))
        return Zoom(previous, t);
      if (Curvature(t)) return true;
      if (t.slope >= 0.0) return Zoom(t, previous);
      const double next = CubicStep(previous, t, 1.1 * t.step, o_.max_step_expansion * t.step);
      previous = t;
      step = next;
    }
    return false;
  }

 private:
  Trial Try(double step) {
    ++used_;
    ++*evaluations_;
    *x_new_ = x_ + step * d_;
    Trial t;
    t.step = step;
    t.ok = f_.Evaluate(x_new_->data(), cost_new_, g_new_->data()) && std::isfinite(*cost_new_) &&
           g_new_->allFinite();
    if (t.ok) {
      t.cost = *cost_new_;
      t.slope = g_new_->dot(d_);
    }
    return t;
  }
  bool SufficientDecrease(const Trial& t) const {
    return t.ok && t.cost <= start_.cost + o_.sufficient_decrease * t.step * start_.slope;
  }
  bool Curvature(const Trial& t) const { return std::abs(t.slope) <= -o_.curvature * start_.slope; }

  // lo: the best step so far satisfying sufficient decrease; the bracket
  // [lo, hi] (either order) holds a step satisfying both conditions.
  bool Zoom(Trial lo, Trial hi) {
    while (used_ < max_evaluations_) {
      const double width = std::abs(hi.step - lo.step);
      if (width <= 1e-12 * std::max(1.0, lo.step)) break;
      const double a = std::min(lo.step, hi.step) + 0.1 * width;
      const double b = std::max(lo.step, hi.step) - 0.1 * width;
      const Trial t = Try(CubicStep(lo, hi, a, b));
      if (!SufficientDecrease(t) || t.cost >= lo.cost) {
        hi = t;
        continue;
      }
      if (Curvature(t)) return true;
      if (t.slope * (hi.step - lo.step) >= 0.0) hi = lo;
      lo = t;
    }
    // Out of evaluations: the best decrease found will do (one more, to
    // leave the function evaluated there).
    return lo.step > 0.0 && Try(lo.step).ok;
  }

  const ceres::FirstOrderFunction& f_;
  const LbfgsOptions& o_;
  const Eigen::VectorXd& x_;
  const Eigen::VectorXd& d_;
  const Trial start_;
  const int max_evaluations_;
  int* evaluations_;
  int used_ = 0;
  Eigen::VectorXd *x_new_ = nullptr, *g_new_ = nullptr;
  double* cost_new_ = nullptr;
};

}  // namespace

LbfgsSummary MinimizeLbfgs(const ceres::FirstOrderFunction& f, const LbfgsOptions& o,
                           double* x_io) {
  const auto start = std::chrono::steady_clock::now();
  const int n = f.NumParameters();
  Eigen::Map<Eigen::VectorXd> x_out(x_io, n);
  Eigen::VectorXd x = x_out, g(n), d(n), x_new(n), g_new(n);
  LbfgsMemory memory(n, o.rank);
  LbfgsSummary summary;
  double cost = 0.0;
  ++summary.evaluations;
  if (!f.Evaluate(x.data(), &cost, g.data()) || !std::isfinite(cost) || !g.allFinite()) {
    summary.message = "the function failed at the start";
    return summary;
  }
  summary.initial_cost = cost;
  double previous_cost = cost;
  while (true) {
    if (g.lpNorm<Eigen::Infinity>() <= o.gradient_tolerance) {
      summary.termination = LbfgsTermination::kConverged;
      summary.message = "gradient tolerance reached";
      break;
    }
    if (summary.iterations >= o.max_iterations) {
      summary.termination = LbfgsTermination::kNoConvergence;
      summary.message = "iteration limit reached";
      break;
    }
    const int evaluations_left = o.max_evaluations > 0 ? o.max_evaluations - summary.evaluations
                                                       : o.max_line_search_evaluations;
    if (evaluations_left <= 0) {
      summary.termination = LbfgsTermination::kNoConvergence;
      summary.message = "evaluation limit reached";
      break;
    }
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    if (elapsed.count() >= o.max_time_s) {
      summary.termination = LbfgsTermination::kNoConvergence;
      summary.message = "time limit reached";
      break;
    }
    memory.Direction(g, &d);
    double slope = g.dot(d);
    if (!(slope < 0.0)) {  // Not a descent direction: start the memory over.
      memory.Clear();
      d = -g;
      slope = -g.squaredNorm();
    }
    double new_cost = 0.0;
    WolfeLineSearch line_search(f, o, x, cost, d, slope,
                                std::min(o.max_line_search_evaluations, evaluations_left),
                                &summary.evaluations);
    // The first trial step, as Ceres': at most 1; without curvature pairs
    // 1 / max|g|, otherwise the step at which the last decrease would repeat
    // along a quadratic model (Nocedal & Wright eq. 3.60).
    double first_step = std::min(1.0, 2.0 * (cost - previous_cost) / slope);
    if (memory.size() == 0 || !(first_step > 0.0))
      first_step = std::min(1.0, 1.0 / g.lpNorm<Eigen::Infinity>());
    if (!line_search.Search(first_step, &x_new, &g_new, &new_cost)) {
      if (memory.size() > 0) {  // Try once more along the steepest descent.
        memory.Clear();
        continue;
      }
      summary.termination = LbfgsTermination::kLineSearchFailed;
      summary.message = "the line search found no acceptable step";
      break;
    }
    ++summary.iterations;
    const double step_norm = (x_new - x).norm();
    const double x_norm = x.norm();
    memory.Add(x_new - x, g_new - g);
    std::swap(x, x_new);
    std::swap(g, g_new);
    previous_cost = cost;
    cost = new_cost;
    if (std::abs(previous_cost - cost) <= o.function_tolerance * std::abs(previous_cost)) {
      summary.termination = LbfgsTermination::kConverged;
      summary.message = "function tolerance reached";
      break;
    }
    if (step_norm <= o.parameter_tolerance * (x_norm + o.parameter_tolerance)) {
      summary.termination = LbfgsTermination::kConverged;
      summary.message = "parameter tolerance reached";
      break;
    }
  }
  x_out = x;
  summary.final_cost = cost;
  return summary;
}

namespace {

// Ceres' GradientProblem owns its function: this one forwards, and counts
// the evaluations (Ceres' summary does not).
class ForwardedFunction : public ceres::FirstOrderFunction {
 public:
  ForwardedFunction(const ceres::FirstOrderFunction& f, int* evaluations)
      : f_(f), evaluations_(evaluations) {}
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    ++*evaluations_;
    return f_.Evaluate(x, cost, gradient);
  }
  int NumParameters() const override { return f_.NumParameters(); }

 private:
  const ceres::FirstOrderFunction& f_;
  int* evaluations_;
};

}  // namespace

LbfgsSummary MinimizeWithCeres(const ceres::FirstOrderFunction& f, const LbfgsOptions& o,
                               double* x) {
  ceres::GradientProblemSolver::Options solver;
  solver.line_search_direction_type = ceres::LBFGS;
  solver.line_search_type = ceres::WOLFE;
  solver.line_search_interpolation_type = ceres::CUBIC;
  solver.max_lbfgs_rank = o.rank;
  solver.use_approximate_eigenvalue_bfgs_scaling = true;  // H0 = s^T y / y^T y.
  solver.max_num_iterations = o.max_iterations;
  solver.max_solver_time_in_seconds = o.max_time_s;
  solver.function_tolerance = o.function_tolerance;
  solver.gradient_tolerance = o.gradient_tolerance;
  solver.parameter_tolerance = o.parameter_tolerance;
  solver.line_search_sufficient_function_decrease = o.sufficient_decrease;
  solver.line_search_sufficient_curvature_decrease = o.curvature;
  solver.max_line_search_step_expansion = o.max_step_expansion;
  solver.max_num_line_search_step_size_iterations = o.max_line_search_evaluations;
  solver.logging_type = ceres::SILENT;
  LbfgsSummary summary;
  ceres::GradientProblem problem(new ForwardedFunction(f, &summary.evaluations));
  ceres::GradientProblemSolver::Summary result;
  ceres::Solve(solver, problem, x, &result);
  summary.message = result.message;
  summary.iterations = std::max(static_cast<int>(result.iterations.size()) - 1, 0);
  summary.initial_cost = result.initial_cost;
  summary.final_cost = result.final_cost;
  switch (result.termination_type) {
    case ceres::CONVERGENCE:
      summary.termination = LbfgsTermination::kConverged;
      break;
    case ceres::NO_CONVERGENCE:
      summary.termination = LbfgsTermination::kNoConvergence;
      break;
    default:  // FAILURE, USER_FAILURE: at the start, or no acceptable step.
      summary.termination = result.iterations.empty() || !std::isfinite(result.initial_cost)
                                ? LbfgsTermination::kFailure
                                : LbfgsTermination::kLineSearchFailed;
      break;
  }
  return summary;
}

}  // namespace eva::internal
