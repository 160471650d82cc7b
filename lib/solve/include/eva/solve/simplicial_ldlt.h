// SimplicialLdlt: Eigen 3.4's SimplicialLDLT<SparseMatrix<double>, Upper,
// NaturalOrdering<int>> (the factorization Ceres' EIGEN_SPARSE solver runs
// on its preordered J^T J), for one sparsity pattern factored many times:
// the same floating-point operations in the same order, so the same L, D
// and solutions to the bit, with the symbolic work (the elimination tree,
// each row's pattern in Eigen's topological order, where each entry of L
// goes) done once in the constructor instead of in every factorization.
// Internal to the planning layer.
//
// The matrix is column-major and compressed, and only its entries (i, k)
// with i <= k are read (its upper triangle), in storage order, as Eigen
// reads them; LDLT does not need it to be positive definite, only its
// pivots to be non-zero.
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

namespace eva::internal {

class SimplicialLdlt {
 public:
  // The pattern of the matrices to factor (their values are not read).
  explicit SimplicialLdlt(const Eigen::SparseMatrix<double>& pattern);
  // Factors a matrix of that pattern (the same outer and inner indices);
  // false if a pivot is zero (Eigen's NumericalIssue), and then Solve must
  // not be called.
  bool Factorize(const Eigen::SparseMatrix<double>& a);
  // x = A^-1 b, after a successful Factorize.
  void Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x) const;

 private:
  struct Scatter {
    int value;  // Index into the matrix's values.
    int row;
  };
  struct Update {
    int column;  // i: L(k, i) is non-zero,
    int slot;    // stored at this index of l_.
  };
  int n_ = 0;
  std::vector<int> column_start_;  // L's columns: Lp.
  std::vector<int> row_;           // L's row indices: Li.
  std::vector<Scatter> scatter_;   // Per row k, A(0..k, k), by scatter_start_.
  std::vector<int> scatter_start_;
  std::vector<Update> updates_;  // Per row k, its pattern in Eigen's order.
  std::vector<int> update_start_;
  std::vector<double> l_, diagonal_;
  std::vector<double> y_;  // Zero between factorizations.
};

}  // namespace eva::internal
