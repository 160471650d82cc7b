#include "mpcc_preconditioner.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cstring>

#include "eva/common/avx2_clone.h"
#include "eva/common/error.h"
#include "eva/plan/jerk_bspline.h"

namespace eva::internal {
namespace {

// Control point c_s is stored at index s + 1 (c_{-1} first); the free ones
// start at c_2.
constexpr int kFirstFree = 3;

// Adds scale * w w^T to `h` for weights w on stored control points first ..
// first + size - 1, dropping the fixed ones.
void AddOuterProduct(const double* w, int size, int first, double scale, Eigen::MatrixXd* h) {
  for (int a = 0; a < size; ++a)
    for (int b = 0; b < size; ++b) {
      const int i = first + a - kFirstFree, j = first + b - kFirstFree;
      if (i >= 0 && j >= 0) (*h)(i, j) += scale * w[a] * w[b];
    }
}

}  // namespace

Eigen::MatrixXd MpccPreconditioner::ChannelMatrix(const HighLevelMpccOptions& o,
                                                  double reference_speed_mps, int channel) {
  const int n = o.horizon;
  const KnotWeights weights(o.dt_s);
  const std::array<double, 4> jerk = JerkWeights(o.dt_s);
  const double sensitivity = channel < 3 ? 1.0 : std::max(reference_speed_mps, 0.1);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(n, n);
  // Knot i (1 .. N) is stored control points i .. i + 2.
  for (int i = 1; i <= n; ++i) {
    AddOuterProduct(weights.p.data(), 3, i, 2.0 * o.tracking_weight * sensitivity * sensitivity,
                    &h);
    // The progress term's curvature on theta (the linear reward has none).
    if (channel == 3 && o.progress_term == MpccProgressTerm::kTargetRate) {
      AddOuterProduct(weights.v.data(), 3, i, 2.0 * o.progress_weight, &h);
    }
  }
  // Interval i (0 .. N-1) is stored control points i .. i + 3.
  for (int i = 0; i < n; ++i) AddOuterProduct(jerk.data(), 4, i, kNominalJerkCurvature, &h);
  return h;
}

MpccPreconditioner::MpccPreconditioner(const HighLevelMpccOptions& o, double reference_speed_mps)
    : n_(o.horizon), factor_(o.horizon), inverse_diagonal_(o.horizon) {
  for (int c = 0; c < 4; ++c) {
    const Eigen::LLT<Eigen::MatrixXd> llt(ChannelMatrix(o, reference_speed_mps, c));
    if (llt.info() != Eigen::Success) throw Error("High-level MPCC: singular preconditioner");
    const Eigen::MatrixXd l = llt.matrixL();
    for (int k = 0; k < n_; ++k) {
      for (int j = 0; j <= kBand; ++j) factor_[k][j][c] = k - j >= 0 ? l(k, k - j) : 0.0;
      inverse_diagonal_[k][c] = 1.0 / l(k, k);
    }
  }
}

void MpccPreconditioner::MultiplyTransposed(double* x) const {
  // (L^T x)_k = sum_j L(k + j, k) x_{k + j}: in increasing k, x_{k+j} not yet overwritten.
  for (int k = 0; k < n_; ++k) {
    Eigen::Map<Eigen::Vector4d> xk(x + 4 * k);
    Eigen::Vector4d sum = factor_[k][0].cwiseProduct(xk);
    for (int j = 1; j <= kBand && k + j < n_; ++j)
      sum += factor_[k + j][j].cwiseProduct(Eigen::Map<const Eigen::Vector4d>(x + 4 * (k + j)));
    xk = sum;
  }
}

namespace {

// The four channels of a control point side by side (GCC's vector
// extension: one AVX register where the AVX2 clone runs, two SSE ones
// otherwise). Each channel's operations, and their order, are those of the
// Eigen expressions on Vector4d they replace, so the values are the same.
using Channels = double __attribute__((vector_size(32)));

// x[k] = (x[k] - sum over j of factor(k, j) x[k - j step]) / diagonal(k), k
// from `from` to `to` (exclusive) by `step` (+-1), so that the x[k - j step]
// are already solved; each x[k] is four channels, factor(k, j) L's entry j
// off the diagonal that multiplies x[k - j step], for j = 1 .. band while
// k - j step lies in [0, n).
template <class Factor>
[[gnu::always_inline]] inline void Substitute(int from, int to, int step, int n, int band,
                                              Factor factor, const Eigen::Vector4d* inverse,
                                              double* x) {
  for (int k = from; k != to; k += step) {
    Channels xk, l, xj, d;
    std::memcpy(&xk, x + 4 * k, sizeof(xk));
    for (int j = 1; j <= band && k - j * step >= 0 && k - j * step < n; ++j) {
      std::memcpy(&l, factor(k, j).data(), sizeof(l));
      std::memcpy(&xj, x + 4 * (k - j * step), sizeof(xj));
      xk -= l * xj;
    }
    std::memcpy(&d, inverse[k].data(), sizeof(d));
    xk *= d;
    std::memcpy(x + 4 * k, &xk, sizeof(xk));
  }
}

}  // namespace

EVA_ALSO_FOR_AVX2 void MpccPreconditioner::SolveTransposed(double* z) const {
  // L^T is upper triangular: from the last point back, L(k + j, k) = factor_[k + j][j].
  Substitute(
      n_ - 1, -1, -1, n_, kBand, [&](int k, int j) -> const auto& { return factor_[k + j][j]; },
      inverse_diagonal_.data(), z);
}

EVA_ALSO_FOR_AVX2 void MpccPreconditioner::Solve(double* g) const {
  // L is lower triangular: from the first point on, L(k, k - j) = factor_[k][j].
  Substitute(
      0, n_, 1, n_, kBand, [&](int k, int j) -> const auto& { return factor_[k][j]; },
      inverse_diagonal_.data(), g);
}

}  // namespace eva::internal
