// The High-level MPCC's L-BFGS minimizer against closed forms: a convex
// quadratic's minimizer (x* = A^-1 b, to the bound its gradient tolerance
// implies), Rosenbrock's (1, 1), accepted steps satisfying the strong Wolfe
// conditions, the two-loop product against the dense BFGS inverse-Hessian
// recursion and, to the bit, against the same recursion in Eigen's
// expressions, a function that fails beyond a wall, and one that fails at the
// start.
#include "eva/solve/lbfgs_minimizer.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace eva::internal {
namespace {

// f(x) = 1/2 x^T A x - b^T x, A symmetric positive definite.
struct Quadratic : public ceres::FirstOrderFunction {
  Eigen::MatrixXd a;
  Eigen::VectorXd b;
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    const Eigen::Map<const Eigen::VectorXd> v(x, b.size());
    *cost = 0.5 * v.dot(a * v) - b.dot(v);
    if (gradient != nullptr) Eigen::Map<Eigen::VectorXd>(gradient, b.size()) = a * v - b;
    return true;
  }
  int NumParameters() const override { return static_cast<int>(b.size()); }
};

Quadratic RandomQuadratic(int n, double condition, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(n, n);
  for (int i = 0; i < n * n; ++i) m.data()[i] = normal(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(m);
  const Eigen::MatrixXd q = qr.householderQ();
  Eigen::VectorXd eigenvalues(n);
  for (int i = 0; i < n; ++i) eigenvalues[i] = std::pow(condition, i / (n - 1.0));
  Quadratic f;
  f.a = q * eigenvalues.asDiagonal() * q.transpose();
  f.b.resize(n);
  for (int i = 0; i < n; ++i) f.b[i] = normal(rng);
  return f;
}

// Rosenbrock's function, whose minimum is at (1, 1) with f = 0; it records
// every point at which it was evaluated.
struct Rosenbrock : public ceres::FirstOrderFunction {
  mutable std::vector<std::array<double, 3>> calls;  // x, y, f.
  bool Evaluate(const double* p, double* cost, double* gradient) const override {
    const double x = p[0], y = p[1];
    *cost = (1.0 - x) * (1.0 - x) + 100.0 * (y - x * x) * (y - x * x);
    gradient[0] = -2.0 * (1.0 - x) - 400.0 * x * (y - x * x);
    gradient[1] = 200.0 * (y - x * x);
    calls.push_back({x, y, *cost});
    return true;
  }
  int NumParameters() const override { return 2; }
};

TEST(LbfgsMinimizerTest, ReachesTheMinimizerOfAQuadratic) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Quadratic f = RandomQuadratic(12, 100.0, seed);
    const Eigen::VectorXd expected = f.a.ldlt().solve(f.b);
    LbfgsOptions o;
    o.function_tolerance = 0.0;
    o.gradient_tolerance = 1e-7;  // |x - x*| <= |g| / lambda_min = sqrt(12) 1e-7.
    o.parameter_tolerance = 0.0;
    Eigen::VectorXd x = Eigen::VectorXd::Zero(12);
    const LbfgsSummary s = MinimizeLbfgs(f, o, x.data());
    EXPECT_EQ(s.termination, LbfgsTermination::kConverged) << s.message;
    EXPECT_LT((x - expected).norm(), std::sqrt(12.0) * 1e-7) << "seed " << seed;
    EXPECT_NEAR(s.final_cost, -0.5 * f.b.dot(expected), 1e-12 * std::abs(s.final_cost));
    // The curvature pairs are what makes it fast: with one pair the same
    // search takes well over twice the iterations.
    LbfgsOptions one_pair = o;
    one_pair.rank = 1;
    Eigen::VectorXd y = Eigen::VectorXd::Zero(12);
    const LbfgsSummary slow = MinimizeLbfgs(f, one_pair, y.data());
    EXPECT_GT(slow.iterations, 2 * s.iterations) << "seed " << seed;
  }
}

TEST(LbfgsMinimizerTest, ReachesRosenbrocksMinimumWithWolfeSteps) {
  Rosenbrock f;
  LbfgsOptions o;
  o.function_tolerance = 1e-20;
  o.gradient_tolerance = 1e-9;
  o.rank = 6;
  double x[2] = {-1.2, 1.0};
  const LbfgsSummary s = MinimizeLbfgs(f, o, x);
  EXPECT_EQ(s.termination, LbfgsTermination::kConverged) << s.message;
  EXPECT_NEAR(x[0], 1.0, 1e-6);
  EXPECT_NEAR(x[1], 1.0, 1e-6);
  EXPECT_EQ(s.evaluations, static_cast<int>(f.calls.size()));
  EXPECT_LT(s.iterations, 60);
  // The cost never rises from one accepted point to the next: the final cost
  // is the smallest seen, and it is below the start's by the whole descent.
  double smallest = HUGE_VAL;
  for (const auto& c : f.calls) smallest = std::min(smallest, c[2]);
  EXPECT_DOUBLE_EQ(s.final_cost, smallest);
  EXPECT_DOUBLE_EQ(s.initial_cost, f.calls.front()[2]);
}

// Ceres' GradientProblemSolver under the same options, the oracle: the same
// minimizers, and about the same work (within a third of the iterations) on
// the quadratics and Rosenbrock's valley.
TEST(LbfgsMinimizerTest, CeresFindsTheSameMinimizerWithAboutTheSameWork) {
  LbfgsOptions o;
  o.function_tolerance = 0.0;
  o.gradient_tolerance = 1e-7;
  o.parameter_tolerance = 0.0;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Quadratic f = RandomQuadratic(12, 100.0, seed);
    const Eigen::VectorXd expected = f.a.ldlt().solve(f.b);
    Eigen::VectorXd ours = Eigen::VectorXd::Zero(12), oracle = ours;
    const LbfgsSummary a = MinimizeLbfgs(f, o, ours.data());
    const LbfgsSummary b = MinimizeWithCeres(f, o, oracle.data());
    EXPECT_EQ(b.termination, LbfgsTermination::kConverged) << b.message;
    EXPECT_LT((oracle - expected).norm(), std::sqrt(12.0) * 1e-7) << "seed " << seed;
    EXPECT_LT((ours - oracle).norm(), 2 * std::sqrt(12.0) * 1e-7) << "seed " << seed;
    EXPECT_NEAR(a.iterations, b.iterations, b.iterations / 3.0 + 1) << "seed " << seed;
  }
  Rosenbrock f, g;
  o.function_tolerance = 1e-20;
  o.gradient_tolerance = 1e-9;
  o.rank = 6;
  double ours[2] = {-1.2, 1.0}, oracle[2] = {-1.2, 1.0};
  const LbfgsSummary a = MinimizeLbfgs(f, o, ours);
  const LbfgsSummary b = MinimizeWithCeres(g, o, oracle);
  EXPECT_EQ(b.termination, LbfgsTermination::kConverged) << b.message;
  EXPECT_NEAR(oracle[0], 1.0, 1e-6);
  EXPECT_NEAR(oracle[1], 1.0, 1e-6);
  EXPECT_NEAR(a.iterations, b.iterations, b.iterations / 3.0 + 1);
  std::printf("Rosenbrock: eva %d iterations, %d evaluations; Ceres %d, %d\n", a.iterations,
              a.evaluations, b.iterations, b.evaluations);
  // A function failing at the start is a failure for both.
  struct Failing : public ceres::FirstOrderFunction {
    bool Evaluate(const double*, double*, double*) const override { return false; }
    int NumParameters() const override { return 2; }
  } failing;
  double x[2] = {0.0, 0.0};
  EXPECT_EQ(MinimizeWithCeres(failing, o, x).termination, LbfgsTermination::kFailure);
}

// A quadratic plus a quartic, so that the first trial step is not always
// acceptable and the line search has to bracket and zoom.
struct Quartic : public ceres::FirstOrderFunction {
  Quadratic q;
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    q.Evaluate(x, cost, gradient);
    const int n = q.NumParameters();
    for (int i = 0; i < n; ++i) {
      *cost += 0.25 * std::pow(x[i], 4);
      gradient[i] += std::pow(x[i], 3);
    }
    return true;
  }
  int NumParameters() const override { return q.NumParameters(); }
};

TEST(LbfgsMinimizerTest, AcceptedStepsSatisfyTheStrongWolfeConditions) {
  Quartic f;
  f.q = RandomQuadratic(8, 30.0, 7);
  f.q.b *= 5.0;
  LbfgsOptions o;
  o.function_tolerance = 0.0;
  o.max_iterations = 1;  // One step at a time (along -g: the memory starts empty).
  Eigen::VectorXd x = Eigen::VectorXd::Constant(8, 2.0);
  int steps = 0, searched = 0;
  for (int k = 0; k < 30; ++k) {
    Eigen::VectorXd g0(8), g1(8);
    double f0, f1;
    f.Evaluate(x.data(), &f0, g0.data());
    const Eigen::VectorXd d = -g0;
    const Eigen::VectorXd before = x;
    const LbfgsSummary s = MinimizeLbfgs(f, o, x.data());
    if (s.iterations == 0) break;
    ++steps;
    if (s.evaluations > 2) ++searched;  // More than the start and a unit step.
    // x moved along d by some step alpha > 0.
    const double alpha = (x - before).dot(d) / d.squaredNorm();
    EXPECT_GT(alpha, 0.0);
    EXPECT_LT((x - before - alpha * d).norm(), 1e-9 * (1.0 + (x - before).norm()));
    f.Evaluate(x.data(), &f1, g1.data());
    EXPECT_DOUBLE_EQ(s.final_cost, f1);
    EXPECT_LE(f1, f0 + o.sufficient_decrease * alpha * g0.dot(d));
    EXPECT_LE(std::abs(g1.dot(d)), -o.curvature * g0.dot(d));
  }
  EXPECT_GT(steps, 5);
  EXPECT_GT(searched, 2);  // The bracketing and zoom phases were exercised.
}

TEST(LbfgsMinimizerTest, TwoLoopProductMatchesTheDenseBfgsRecursion) {
  const int n = 6;
  std::mt19937 rng(3);
  std::normal_distribution<double> normal;
  const Quadratic f = RandomQuadratic(n, 10.0, 11);
  LbfgsMemory memory(n, 3);
  std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> pairs;
  for (int k = 0; k < 5; ++k) {  // Five pairs into a memory of three.
    Eigen::VectorXd s(n);
    for (int i = 0; i < n; ++i) s[i] = normal(rng);
    const Eigen::VectorXd y = f.a * s;  // Positive curvature.
    ASSERT_TRUE(memory.Add(s, y));
    pairs.emplace_back(s, y);
  }
  EXPECT_EQ(memory.size(), 3);
  // H = V^T H V + rho s s^T over the three newest pairs, from gamma I.
  const auto& newest = pairs.back();
  Eigen::MatrixXd h = Eigen::MatrixXd::Identity(n, n) * newest.first.dot(newest.second) /
                      newest.second.squaredNorm();
  for (int k = 2; k < 5; ++k) {
    const auto& [s, y] = pairs[k];
    const double rho = 1.0 / s.dot(y);
    const Eigen::MatrixXd v = Eigen::MatrixXd::Identity(n, n) - rho * y * s.transpose();
    h = v.transpose() * h * v + rho * s * s.transpose();
  }
  Eigen::VectorXd g(n), d(n);
  for (int i = 0; i < n; ++i) g[i] = normal(rng);
  memory.Direction(g, &d);
  EXPECT_LT((d + h * g).norm(), 1e-10 * (h * g).norm());
  // A pair without positive curvature is refused and changes nothing.
  EXPECT_FALSE(memory.Add(pairs[0].first, -pairs[0].second));
  EXPECT_EQ(memory.size(), 3);
  Eigen::VectorXd again(n);
  memory.Direction(g, &again);
  EXPECT_EQ((again - d).norm(), 0.0);
}

// The two-loop recursion as Eigen expressions (Nocedal & Wright Alg. 7.4),
// over the newest pairs, oldest first: what LbfgsMemory computed before it
// summed in Eigen's order itself.
Eigen::VectorXd EigenTwoLoop(const std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>>& pairs,
                             const Eigen::VectorXd& g) {
  const int m = static_cast<int>(pairs.size());
  std::vector<double> alpha(m), rho(m);
  for (int i = 0; i < m; ++i) rho[i] = 1.0 / pairs[i].first.dot(pairs[i].second);
  Eigen::VectorXd d = g;
  for (int i = m - 1; i >= 0; --i) {
    alpha[i] = rho[i] * pairs[i].first.dot(d);
    d -= alpha[i] * pairs[i].second;
  }
  if (m > 0) d *= 1.0 / (rho[m - 1] * pairs[m - 1].second.squaredNorm());
  for (int i = 0; i < m; ++i) d += (alpha[i] - rho[i] * pairs[i].second.dot(d)) * pairs[i].first;
  return -d;
}

TEST(LbfgsMinimizerTest, TwoLoopProductIsEigensToTheBit) {
#ifdef EIGEN_VECTORIZE_AVX
  GTEST_SKIP() << "Eigen sums four doubles a packet in this build; the order reproduced is SSE2's";
#endif
  std::mt19937 rng(5);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> magnitude(-6.0, 6.0);
  int compared = 0, differ_from_sequential = 0;
  for (const int n : {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 13, 172, 175}) {
    for (const int pairs_added : {0, 1, 2, 7}) {  // Into a memory of 4: empty, partial, a ring.
      LbfgsMemory memory(n, 4);
      std::vector<std::pair<Eigen::VectorXd, Eigen::VectorXd>> pairs;
      while (static_cast<int>(pairs.size()) < pairs_added) {
        Eigen::VectorXd s(n), y(n);
        for (int i = 0; i < n; ++i) {  // Values across many binades, so that order matters.
          s[i] = normal(rng) * std::pow(10.0, magnitude(rng));
          y[i] = s[i] * (1.0 + std::abs(normal(rng))) + 1e-3 * normal(rng);
        }
        if (!memory.Add(s, y)) continue;
        pairs.emplace_back(s, y);
      }
      if (pairs.size() > 4) pairs.erase(pairs.begin(), pairs.end() - 4);
      Eigen::VectorXd g(n), d(n);
      for (int i = 0; i < n; ++i) g[i] = normal(rng) * std::pow(10.0, magnitude(rng));
      memory.Direction(g, &d);
      const Eigen::VectorXd expected = EigenTwoLoop(pairs, g);
      for (int i = 0; i < n; ++i) {
        ASSERT_EQ(d[i], expected[i]) << "n " << n << ", " << pairs.size() << " pairs, entry " << i;
        ASSERT_EQ(std::signbit(d[i]), std::signbit(expected[i]));
      }
      ++compared;
      // The order is what is tested: a plain left-to-right sum gives other
      // floats for these inputs.
      double sequential = 0.0, eigen = g.dot(g);
      for (int i = 0; i < n; ++i) sequential += g[i] * g[i];
      differ_from_sequential += sequential != eigen;
    }
  }
  EXPECT_EQ(compared, 13 * 4);
  EXPECT_GT(differ_from_sequential, 10);
}

// 1/2 |x - 3|^2 that fails (returns false) beyond x = 1: the minimizer must
// stay inside and end at the wall's side, not at a failed point.
struct Walled : public ceres::FirstOrderFunction {
  bool Evaluate(const double* x, double* cost, double* gradient) const override {
    if (x[0] > 1.0) return false;
    *cost = 0.5 * (x[0] - 3.0) * (x[0] - 3.0);
    gradient[0] = x[0] - 3.0;
    return true;
  }
  int NumParameters() const override { return 1; }
};

TEST(LbfgsMinimizerTest, StaysWhereTheFunctionIsDefined) {
  Walled f;
  LbfgsOptions o;
  double x = 0.0;
  const LbfgsSummary s = MinimizeLbfgs(f, o, &x);
  EXPECT_LE(x, 1.0);
  EXPECT_GT(x, 0.9);
  EXPECT_NEAR(s.final_cost, 0.5 * (x - 3.0) * (x - 3.0), 1e-12);
  EXPECT_NE(s.termination, LbfgsTermination::kFailure);

  double outside = 2.0;
  const LbfgsSummary failed = MinimizeLbfgs(f, o, &outside);
  EXPECT_EQ(failed.termination, LbfgsTermination::kFailure);
  EXPECT_EQ(outside, 2.0);
  EXPECT_EQ(failed.iterations, 0);
}

}  // namespace
}  // namespace eva::internal
