#include "plan/banded_cholesky.h"

#include <algorithm>
#include <cmath>

namespace eva::internal {

bool BandedCholesky::Factor() {
  for (int i = 0; i < n_; ++i) {
    const int first = std::max(0, i - b_);
    for (int j = first; j <= i; ++j) {
      double s = band_[Slot(i, j)];
      for (int k = first; k < j; ++k) s -= band_[Slot(i, k)] * band_[Slot(j, k)];
      if (j < i) {
        band_[Slot(i, j)] = s / band_[Slot(j, j)];
      } else {
        if (!(s > 0.0) || !std::isfinite(s)) return false;
        band_[Slot(i, i)] = std::sqrt(s);
      }
    }
  }
  return true;
}

double BandedCholesky::QuadraticForm(const Eigen::VectorXd& x) const {
  double sum = 0.0;
  for (int i = 0; i < n_; ++i) {
    double off = 0.0;
    for (int j = std::max(0, i - b_); j < i; ++j) off += band_[Slot(i, j)] * x[j];
    sum += x[i] * (band_[Slot(i, i)] * x[i] + 2.0 * off);
  }
  return sum;
}

void BandedCholesky::Solve(Eigen::VectorXd* x) const {
  Eigen::VectorXd& v = *x;
  for (int i = 0; i < n_; ++i) {  // L y = x.
    double s = v[i];
    for (int k = std::max(0, i - b_); k < i; ++k) s -= band_[Slot(i, k)] * v[k];
    v[i] = s / band_[Slot(i, i)];
  }
  for (int i = n_ - 1; i >= 0; --i) {  // L^T x = y.
    double s = v[i];
    for (int k = i + 1; k <= std::min(n_ - 1, i + b_); ++k) s -= band_[Slot(k, i)] * v[k];
    v[i] = s / band_[Slot(i, i)];
  }
}

}  // namespace eva::internal
