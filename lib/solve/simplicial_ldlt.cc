#include "eva/solve/simplicial_ldlt.h"

#include <algorithm>

namespace eva::internal {

// Eigen's analyzePattern_preordered (the elimination tree and L's column
// counts) and the pattern walk of its factorize_preordered, recorded.
SimplicialLdlt::SimplicialLdlt(const Eigen::SparseMatrix<double>& pattern)
    : n_(static_cast<int>(pattern.rows())) {
  const int* outer = pattern.outerIndexPtr();
  const int* inner = pattern.innerIndexPtr();
  std::vector<int> parent(n_, -1), tags(n_), count(n_, 0);
  for (int k = 0; k < n_; ++k) {
    tags[k] = k;
    for (int q = outer[k]; q < outer[k + 1]; ++q) {
      int i = inner[q];
      if (i >= k) continue;
      for (; tags[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        ++count[i];
        tags[i] = k;
      }
    }
  }
  column_start_.assign(n_ + 1, 0);
  for (int k = 0; k < n_; ++k) column_start_[k + 1] = column_start_[k] + count[k];
  row_.assign(column_start_[n_], 0);
  l_.assign(column_start_[n_], 0.0);
  diagonal_.assign(n_, 0.0);
  y_.assign(n_, 0.0);
  // Each row's pattern as factorize_preordered stacks it: for every entry
  // (i, k), the path from i up the tree to a visited node, pushed so that
  // the stack is read in topological order.
  std::vector<int> stack(n_), path(n_), filled(n_, 0);
  std::fill(tags.begin(), tags.end(), -1);
  scatter_start_.assign(n_ + 1, 0);
  update_start_.assign(n_ + 1, 0);
  for (int k = 0; k < n_; ++k) {
    int top = n_;
    tags[k] = k;
    for (int q = outer[k]; q < outer[k + 1]; ++q) {
      int i = inner[q];
      if (i > k) continue;
      scatter_.push_back({q, i});
      int len = 0;
      for (; tags[i] != k; i = parent[i]) {
        path[len++] = i;
        tags[i] = k;
      }
      while (len > 0) stack[--top] = path[--len];
    }
    for (; top < n_; ++top) {
      const int i = stack[top];
      const int slot = column_start_[i] + filled[i]++;
      row_[slot] = k;
      updates_.push_back({i, slot});
    }
    scatter_start_[k + 1] = static_cast<int>(scatter_.size());
    update_start_[k + 1] = static_cast<int>(updates_.size());
  }
}

// factorize_preordered<true>'s numeric loops.
bool SimplicialLdlt::Factorize(const Eigen::SparseMatrix<double>& a) {
  const double* values = a.valuePtr();
  double* y = y_.data();
  for (int k = 0; k < n_; ++k) {
    for (int s = scatter_start_[k]; s < scatter_start_[k + 1]; ++s) {
      y[scatter_[s].row] += values[scatter_[s].value];
    }
    double d = y[k] * 1.0 + 0.0;  // Eigen's shift: scale 1, offset 0.
    y[k] = 0.0;
    for (int u = update_start_[k]; u < update_start_[k + 1]; ++u) {
      const int i = updates_[u].column;
      const double yi = y[i];
      y[i] = 0.0;
      const double l_ki = yi / diagonal_[i];
      for (int q = column_start_[i]; q < updates_[u].slot; ++q) y[row_[q]] -= l_[q] * yi;
      d -= l_ki * yi;
      l_[updates_[u].slot] = l_ki;
    }
    diagonal_[k] = d;
    // Eigen stops here. y is all zero again: every entry row k touched is
    // in its pattern, and was cleared.
    if (d == 0.0) return false;
  }
  return true;
}

// _solve_impl: L (unit lower, by columns, skipping zeros as Eigen's
// forward substitution does), D^-1 as (1 / d) x, L^T (by L's columns).
void SimplicialLdlt::Solve(const Eigen::VectorXd& b, Eigen::VectorXd* x_out) const {
  Eigen::VectorXd& x = *x_out;
  x = b;
  for (int i = 0; i < n_; ++i) {
    const double t = x[i];
    if (t == 0.0) continue;
    for (int q = column_start_[i]; q < column_start_[i + 1]; ++q) x[row_[q]] -= t * l_[q];
  }
  for (int i = 0; i < n_; ++i) x[i] = (1.0 / diagonal_[i]) * x[i];
  for (int i = n_ - 1; i >= 0; --i) {
    double t = x[i];
    for (int q = column_start_[i]; q < column_start_[i + 1]; ++q) t -= l_[q] * x[row_[q]];
    x[i] = t;
  }
}

}  // namespace eva::internal
