// BandedCholesky: the Cholesky factorization L L^T of a symmetric positive
// definite n x n matrix whose entries vanish beyond `half_bandwidth` of the
// diagonal, and solves with it, internal to the planning layer. Stores the
// lower band only (n (b + 1) numbers); factoring costs O(n b^2) and a solve
// O(n b), against O(n^3) and O(n^2) dense.
//
// Fill the band with Add (the upper triangle is implied), then Factor; Solve
// may be called any number of times after it.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <vector>

namespace eva::internal {

class BandedCholesky {
 public:
  BandedCholesky(int n, int half_bandwidth)
      : n_(n), b_(half_bandwidth), band_(static_cast<size_t>(n) * (half_bandwidth + 1), 0.0) {}

  int size() const { return n_; }
  // A(i, j) += value, for i >= j >= i - half_bandwidth (the lower band).
  void Add(int i, int j, double value) { band_[Slot(i, j)] += value; }
  double At(int i, int j) const { return band_[Slot(i, j)]; }
  void SetZero() { std::fill(band_.begin(), band_.end(), 0.0); }
  // x^T A x, before Factor.
  double QuadraticForm(const Eigen::VectorXd& x) const;
  // Factors in place. False if the matrix is not (numerically) positive
  // definite, then the band holds garbage.
  bool Factor();
  // x = A^{-1} x, after Factor.
  void Solve(Eigen::VectorXd* x) const;

 private:
  size_t Slot(int i, int j) const { return static_cast<size_t>(i) * (b_ + 1) + (i - j); }
  int n_, b_;
  std::vector<double> band_;  // Row i: A(i, i), A(i, i - 1), ..., A(i, i - b).
};

}  // namespace eva::internal
