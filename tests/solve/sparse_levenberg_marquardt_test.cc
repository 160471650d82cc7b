#include "eva/solve/sparse_levenberg_marquardt.h"

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eva/common/error.h"

namespace eva::internal {
namespace {

// Nonlinear residual blocks of every shape the solver takes, on 3-vectors:
//   kind 0 (3 residuals, 1 block): Rosenbrock-like, 10 (b - a^2), 1 - a, c - 0.5;
//   kind 1 (2 residuals, 2 blocks): sin(y0 - x1), y1 x2 - 1;
//   kind 2 (1 residual, 1 block): the hinge max(0, 1 - |x|^2);
//   kind 3 (3 residuals, 3 blocks): x - 2 y + z.
// A block of kind 0 fails to evaluate where a > fail_above (if set).
struct TestBlock {
  int kind;
  LmResidualBlock shape;
};

bool EvaluateBlock(int kind, double fail_above, double const* const* p, double* r, double** j) {
  const auto want = [&](int b) { return j != nullptr && j[b] != nullptr; };
  switch (kind) {
    case 0: {
      const double a = p[0][0], b = p[0][1], c = p[0][2];
      if (a > fail_above) return false;
      r[0] = 10.0 * (b - a * a);
      r[1] = 1.0 - a;
      r[2] = c - 0.5;
      if (want(0)) {
        const double jac[9] = {-20.0 * a, 10.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 1.0};
        std::copy(jac, jac + 9, j[0]);
      }
      return true;
    }
    case 1: {
      const double* x = p[0];
      const double* y = p[1];
      r[0] = std::sin(y[0] - x[1]);
      r[1] = y[1] * x[2] - 1.0;
      const double c = std::cos(y[0] - x[1]);
      if (want(0)) {
        const double jac[6] = {0.0, -c, 0.0, 0.0, 0.0, y[1]};
        std::copy(jac, jac + 6, j[0]);
      }
      if (want(1)) {
        const double jac[6] = {c, 0.0, 0.0, 0.0, x[2], 0.0};
        std::copy(jac, jac + 6, j[1]);
      }
      return true;
    }
    case 2: {
      const double* x = p[0];
      const double n2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
      const bool active = n2 < 1.0;
      r[0] = active ? 1.0 - n2 : 0.0;
      if (want(0)) {
        for (int k = 0; k < 3; ++k) j[0][k] = active ? -2.0 * x[k] : 0.0;
      }
      return true;
    }
    default: {
      for (int k = 0; k < 3; ++k) r[k] = p[0][k] - 2.0 * p[1][k] + p[2][k];
      for (int b = 0; b < 3; ++b) {
        if (!want(b)) continue;
        const double w = b == 1 ? -2.0 : 1.0;
        for (int k = 0; k < 9; ++k) j[b][k] = k % 4 == 0 ? w : 0.0;
      }
      return true;
    }
  }
}

class TestResiduals final : public LmResiduals {
 public:
  TestResiduals(const std::vector<TestBlock>& blocks, double fail_above)
      : blocks_(blocks), fail_above_(fail_above) {}
  bool Evaluate(int block, double const* const* p, double* r, double** j) const override {
    return EvaluateBlock(blocks_[block].kind, fail_above_, p, r, j);
  }

 private:
  const std::vector<TestBlock>& blocks_;
  double fail_above_;
};

class TestCost final : public ceres::CostFunction {
 public:
  TestCost(const TestBlock& block, double fail_above) : kind_(block.kind), fail_above_(fail_above) {
    set_num_residuals(block.shape.residuals);
    for (int b = 0; b < block.shape.num_parameters; ++b)
      mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* p, double* r, double** j) const override {
    return EvaluateBlock(kind_, fail_above_, p, r, j);
  }

 private:
  int kind_;
  double fail_above_;
};

// A chain of `n` blocks (x_0 constant): every kind on every stretch of it.
std::vector<TestBlock> Chain(int n) {
  std::vector<TestBlock> blocks;
  for (int i = 1; i < n; ++i) {
    blocks.push_back({0, {3, 1, {i, 0, 0}}});
    blocks.push_back({2, {1, 1, {i, 0, 0}}});
    blocks.push_back({1, {2, 2, {i - 1, i, 0}}});
    if (i + 1 < n) blocks.push_back({3, {3, 3, {i - 1, i, i + 1}}});
  }
  return blocks;
}

std::vector<Eigen::Vector3d> Start(int n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<Eigen::Vector3d> x(n);
  for (auto& v : x) v = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return x;
}

struct Outcome {
  std::vector<Eigen::Vector3d> x;
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
  std::string termination;
  int rejected_steps = 0;  // Ceres' unsuccessful steps.
};

Outcome SolveWithCeres(const std::vector<TestBlock>& blocks, std::vector<Eigen::Vector3d> x,
                       const LmOptions& o, double fail_above) {
  ceres::Problem problem;
  for (auto& v : x) problem.AddParameterBlock(v.data(), 3);
  problem.SetParameterBlockConstant(x[0].data());
  for (const TestBlock& b : blocks) {
    std::vector<double*> parameters;
    for (int k = 0; k < b.shape.num_parameters; ++k) {
      parameters.push_back(x[b.shape.parameters[k]].data());
    }
    problem.AddResidualBlock(new TestCost(b, fail_above), nullptr, parameters);
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  solver.sparse_linear_algebra_library_type = ceres::EIGEN_SPARSE;
  solver.max_num_iterations = o.max_iterations;
  solver.function_tolerance = o.function_tolerance;
  solver.num_threads = 1;
  solver.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver, &problem, &summary);
  return {x,
          static_cast<int>(summary.iterations.size()) - 1,
          summary.initial_cost,
          summary.final_cost,
          ceres::TerminationTypeToString(summary.termination_type),
          summary.num_unsuccessful_steps};
}

Outcome SolveWithEva(const std::vector<TestBlock>& blocks, std::vector<Eigen::Vector3d> x,
                     const LmOptions& o, double fail_above) {
  std::vector<LmResidualBlock> shapes;
  for (const TestBlock& b : blocks) shapes.push_back(b.shape);
  std::vector<bool> constant(x.size(), false);
  constant[0] = true;
  const LmSummary s = MinimizeLikeCeres(shapes, TestResiduals(blocks, fail_above), constant, o, &x);
  return {x, s.iterations, s.initial_cost, s.final_cost, s.termination};
}

void ExpectSame(const Outcome& eva, const Outcome& ceres, const std::string& what) {
  EXPECT_EQ(eva.termination, ceres.termination) << what;
  EXPECT_EQ(eva.iterations, ceres.iterations) << what;
  EXPECT_EQ(eva.initial_cost, ceres.initial_cost) << what;
  EXPECT_EQ(eva.final_cost, ceres.final_cost) << what;
  ASSERT_EQ(eva.x.size(), ceres.x.size());
  for (size_t i = 0; i < eva.x.size(); ++i) {
    EXPECT_EQ(eva.x[i], ceres.x[i]) << what << ", block " << i;
  }
}

// From random starts of nonlinear chains, with rejected steps on the way:
// Ceres' solution, iterations, costs and termination to the bit.
TEST(SparseLevenbergMarquardtTest, TakesCeresStepsOnNonlinearChains) {
  LmOptions o;
  o.max_iterations = 200;
  o.function_tolerance = 1e-12;
  int converged = 0, rejected = 0;
  for (int n : {2, 3, 7, 20}) {
    for (uint32_t seed = 1; seed <= 5; ++seed) {
      const std::vector<TestBlock> blocks = Chain(n);
      const std::string what = "n " + std::to_string(n) + " seed " + std::to_string(seed);
      const Outcome ceres = SolveWithCeres(blocks, Start(n, seed), o, HUGE_VAL);
      ExpectSame(SolveWithEva(blocks, Start(n, seed), o, HUGE_VAL), ceres, what);
      converged += ceres.termination == "CONVERGENCE";
      rejected += ceres.rejected_steps;
      EXPECT_LT(ceres.final_cost, ceres.initial_cost) << what;
    }
  }
  EXPECT_GE(converged, 15);
  EXPECT_GT(rejected, 0);
}

// Ceres' other ends: the iteration limit, a start at the optimum (the
// gradient tolerance at iteration 0), and steps that fail to evaluate
// (rejected, until the radius or the iterations run out).
TEST(SparseLevenbergMarquardtTest, EndsWhereCeresEnds) {
  const std::vector<TestBlock> blocks = Chain(7);
  LmOptions few;
  few.max_iterations = 3;
  const Outcome limited = SolveWithCeres(blocks, Start(7, 3), few, HUGE_VAL);
  EXPECT_EQ(limited.termination, "NO_CONVERGENCE");
  ExpectSame(SolveWithEva(blocks, Start(7, 3), few, HUGE_VAL), limited, "limited");

  // The optimum of a single Rosenbrock-like block: x_1 = (1, 1, 0.5), where
  // its residuals are zero.
  const std::vector<TestBlock> single = {{0, {3, 1, {1, 0, 0}}}};
  const std::vector<Eigen::Vector3d> optimum = {Eigen::Vector3d::Zero(), {1.0, 1.0, 0.5}};
  const Outcome at_optimum = SolveWithCeres(single, optimum, LmOptions(), HUGE_VAL);
  EXPECT_EQ(at_optimum.iterations, 0);
  EXPECT_EQ(at_optimum.termination, "CONVERGENCE");
  ExpectSame(SolveWithEva(single, optimum, LmOptions(), HUGE_VAL), at_optimum, "at the optimum");

  // Starts where every block evaluates (a <= 0.8) in a problem whose
  // optimum (a = 1) does not: the steps towards it fail and are rejected.
  LmOptions o;
  o.max_iterations = 100;
  int iterations = 0, rejected = 0;
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    const std::string what = "fail above 0.9, seed " + std::to_string(seed);
    std::vector<Eigen::Vector3d> start = Start(7, seed);
    for (auto& v : start) v[0] = std::min(v[0], 0.8);
    const Outcome ceres = SolveWithCeres(blocks, start, o, 0.9);
    ExpectSame(SolveWithEva(blocks, start, o, 0.9), ceres, what);
    iterations += ceres.iterations;
    rejected += ceres.rejected_steps;
  }
  EXPECT_GT(iterations, 5);
  EXPECT_GT(rejected, 0);
  // A start that cannot be evaluated: FAILURE, the parameters as they were.
  const std::vector<Eigen::Vector3d> start = Start(7, 1);
  const Outcome failed = SolveWithCeres(blocks, start, o, -5.0);
  EXPECT_EQ(failed.termination, "FAILURE");
  EXPECT_EQ(failed.x, start);
  ExpectSame(SolveWithEva(blocks, start, o, -5.0), failed, "a failed start");
}

TEST(SparseLevenbergMarquardtTest, RefusesBlocksItDoesNotReproduce) {
  std::vector<Eigen::Vector3d> x(3, Eigen::Vector3d::Zero());
  const std::vector<TestBlock> none;
  const TestResiduals residuals(none, HUGE_VAL);
  const std::vector<bool> first_constant = {true, false, false};
  const auto solve = [&](const LmResidualBlock& b) {
    MinimizeLikeCeres({b}, residuals, first_constant, LmOptions(), &x);
  };
  EXPECT_THROW(solve({4, 1, {1, 0, 0}}), Error);  // Four residuals.
  EXPECT_THROW(solve({3, 1, {0, 0, 0}}), Error);  // Only the constant block.
  EXPECT_THROW(solve({3, 2, {1, 1, 0}}), Error);  // A repeated block.
  EXPECT_THROW(solve({3, 1, {5, 0, 0}}), Error);  // A missing block.
  EXPECT_THROW(MinimizeLikeCeres({}, residuals, first_constant, LmOptions(), &x), Error);
  EXPECT_THROW(MinimizeLikeCeres({{3, 1, {1, 0, 0}}}, residuals, {true}, LmOptions(), &x), Error);
}

}  // namespace
}  // namespace eva::internal
