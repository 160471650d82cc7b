#include "eva/solve/simplicial_ldlt.h"

#include <gtest/gtest.h>

#include <Eigen/SparseCholesky>
#include <random>

namespace eva::internal {
namespace {

using EigenLdlt =
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>>;

// A random symmetric n x n matrix, both triangles stored, each off-diagonal
// entry present with probability `fill`; diagonally dominant (positive
// definite) or not.
Eigen::SparseMatrix<double> RandomSymmetric(int n, double fill, bool dominant, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), coin(0.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < j; ++i) {
      if (coin(*rng) >= fill) continue;
      const double v = u(*rng);
      t.emplace_back(i, j, v);
      t.emplace_back(j, i, v);
    }
    t.emplace_back(j, j, dominant ? n + u(*rng) : u(*rng));
  }
  Eigen::SparseMatrix<double> a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

// Factored and solved as Eigen's SimplicialLDLT does it, to the bit, on
// random patterns (banded-like and scattered, definite and indefinite), and
// refactored with new values on the same pattern.
TEST(SimplicialLdltTest, SolvesAsEigensSimplicialLdltToTheBit) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int compared = 0;
  for (int n : {1, 2, 5, 30, 120}) {
    for (double fill : {0.05, 0.3, 1.0}) {
      for (bool dominant : {true, false}) {
        const Eigen::SparseMatrix<double> pattern = RandomSymmetric(n, fill, dominant, &rng);
        SimplicialLdlt ldlt(pattern);
        for (int refactor = 0; refactor < 3; ++refactor) {
          Eigen::SparseMatrix<double> a = pattern;
          for (int q = 0; q < a.nonZeros(); ++q) a.valuePtr()[q] *= 1.0 + 0.5 * u(rng);
          EigenLdlt eigen;
          eigen.compute(a);
          const bool ok = ldlt.Factorize(a);
          ASSERT_EQ(ok, eigen.info() == Eigen::Success) << n << " " << fill;
          if (!ok) continue;
          Eigen::VectorXd b(n);
          for (int i = 0; i < n; ++i) b[i] = i % 7 == 3 ? 0.0 : u(rng);  // Some zeros.
          Eigen::VectorXd x;
          ldlt.Solve(b, &x);
          const Eigen::VectorXd expected = eigen.solve(b);
          for (int i = 0; i < n; ++i) ASSERT_EQ(x[i], expected[i]) << n << " " << fill << " " << i;
          ++compared;
        }
      }
    }
  }
  EXPECT_GE(compared, 80);
}

// A zero pivot is Eigen's NumericalIssue; the next factorization of a good
// matrix of the same pattern is unaffected.
TEST(SimplicialLdltTest, AZeroPivotFailsAsInEigen) {
  Eigen::SparseMatrix<double> a(3, 3);
  std::vector<Eigen::Triplet<double>> t = {
      {0, 0, 1.0}, {0, 1, 1.0}, {1, 0, 1.0}, {1, 1, 1.0}, {2, 2, 2.0}};
  a.setFromTriplets(t.begin(), t.end());  // Its second pivot is 1 - 1 = 0.
  SimplicialLdlt ldlt(a);
  EXPECT_FALSE(ldlt.Factorize(a));
  EigenLdlt eigen(a);
  EXPECT_EQ(eigen.info(), Eigen::NumericalIssue);
  a.coeffRef(1, 1) = 3.0;
  ASSERT_TRUE(ldlt.Factorize(a));
  Eigen::VectorXd x;
  ldlt.Solve(Eigen::Vector3d(1.0, 2.0, 3.0), &x);
  EXPECT_EQ(x, EigenLdlt(a).solve(Eigen::Vector3d(1.0, 2.0, 3.0)));
}

}  // namespace
}  // namespace eva::internal
