#include "plan/mpcc_preconditioner.h"

#include <Eigen/Cholesky>
#include <algorithm>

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

// The two substitutions run the four channels side by side, in plain loops
// that the AVX2 clone computes as one vector (each channel's operations and
// their order are those of the Eigen expressions they replace).
EVA_ALSO_FOR_AVX2 void MpccPreconditioner::SolveTransposed(double* z) const {
  for (int k = n_ - 1; k >= 0; --k) {
    double zk[4];
    for (int c = 0; c < 4; ++c) zk[c] = z[4 * k + c];
    for (int j = 1; j <= kBand && k + j < n_; ++j) {
      const double* l = factor_[k + j][j].data();
      const double* zj = z + 4 * (k + j);
      for (int c = 0; c < 4; ++c) zk[c] -= l[c] * zj[c];
    }
    const double* inverse = inverse_diagonal_[k].data();
    for (int c = 0; c < 4; ++c) z[4 * k + c] = zk[c] * inverse[c];
  }
}

EVA_ALSO_FOR_AVX2 void MpccPreconditioner::Solve(double* g) const {
  for (int k = 0; k < n_; ++k) {
    double gk[4];
    for (int c = 0; c < 4; ++c) gk[c] = g[4 * k + c];
    for (int j = 1; j <= kBand && k - j >= 0; ++j) {
      const double* l = factor_[k][j].data();
      const double* gj = g + 4 * (k - j);
      for (int c = 0; c < 4; ++c) gk[c] -= l[c] * gj[c];
    }
    const double* inverse = inverse_diagonal_[k].data();
    for (int c = 0; c < 4; ++c) g[4 * k + c] = gk[c] * inverse[c];
  }
}

}  // namespace eva::internal
