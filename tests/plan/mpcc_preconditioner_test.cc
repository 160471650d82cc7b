// The High-level MPCC's preconditioner: P is the Hessian of the quadratic
// model it describes (computed here by finite differences through the
// B-spline functions, not by its own assembly), and L applies as a Cholesky
// factor of P: L^-1 (P x) = L^T x, and L^-T undoes L^T.
#include "mpcc_preconditioner.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>

#include "eva/plan/jerk_bspline.h"

namespace eva::internal {
namespace {

// The model of one channel at free control points x (c_{-1}, c_0, c_1 zero):
// tracking w_t s^2 p_i^2 and progress w_p v_i^2 on knots 1..N, half the
// nominal jerk curvature times j_i^2 on intervals 0..N-1.
double Model(const Eigen::VectorXd& x, const HighLevelMpccOptions& o, double s, bool theta) {
  const int n = o.horizon;
  std::vector<double> c(n + 3, 0.0);
  for (int k = 0; k < n; ++k) c[k + 3] = x[k];
  double f = 0.0;
  for (int i = 1; i <= n; ++i) {
    const KnotState k = KnotFromControlPoints(c[i], c[i + 1], c[i + 2], o.dt_s);
    f += o.tracking_weight * s * s * k.p * k.p;
    if (theta) f += o.progress_weight * k.v * k.v;
  }
  for (int i = 0; i < n; ++i) {
    const double j = JerkFromControlPoints(c[i], c[i + 1], c[i + 2], c[i + 3], o.dt_s);
    f += 0.5 * MpccPreconditioner::kNominalJerkCurvature * j * j;
  }
  return f;
}

TEST(MpccPreconditionerTest, IsTheHessianOfItsModelPerChannel) {
  HighLevelMpccOptions o;
  o.horizon = 12;
  const double speed = 1.7;
  for (int c = 0; c < 4; ++c) {
    const bool theta = c == 3;
    const double s = theta ? speed : 1.0;
    // A quadratic: its Hessian by central differences is exact up to
    // round-off.
    const int n = o.horizon;
    Eigen::MatrixXd h(n, n);
    const double step = 1e-3;
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
        double sum = 0.0;
        for (int sa : {-1, 1})
          for (int sb : {-1, 1}) {
            x.setZero();
            x[a] += sa * step;
            x[b] += sb * step;
            sum += sa * sb * Model(x, o, s, theta);
          }
        h(a, b) = sum / (4.0 * step * step);
      }
    // Absolute: the jerk term's entries (about 1e8) would hide an error in
    // the others (about 1e2) under a relative bound.
    EXPECT_LT((MpccPreconditioner::ChannelMatrix(o, speed, c) - h).cwiseAbs().maxCoeff(), 1e-4)
        << "channel " << c;
  }
}

TEST(MpccPreconditionerTest, AppliesTheCholeskyFactorOfItsMatrix) {
  HighLevelMpccOptions o;  // The default horizon, 40 steps.
  const double speed = 2.3;
  const MpccPreconditioner p(o, speed);
  const int n = o.horizon;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd x(4 * n);
  for (int i = 0; i < 4 * n; ++i) x[i] = u(rng);
  // P x, channel by channel (x interleaves the channels).
  Eigen::VectorXd px(4 * n);
  for (int c = 0; c < 4; ++c) {
    Eigen::VectorXd xc(n);
    for (int k = 0; k < n; ++k) xc[k] = x[4 * k + c];
    const Eigen::VectorXd pc = MpccPreconditioner::ChannelMatrix(o, speed, c) * xc;
    for (int k = 0; k < n; ++k) px[4 * k + c] = pc[k];
  }
  Eigen::VectorXd z = x;
  p.MultiplyTransposed(z.data());  // L^T x.
  Eigen::VectorXd w = px;
  p.Solve(w.data());  // L^-1 P x = L^T x.
  EXPECT_LT((w - z).norm(), 1e-9 * z.norm());
  p.SolveTransposed(z.data());
  EXPECT_LT((z - x).norm(), 1e-9 * x.norm());
}

}  // namespace
}  // namespace eva::internal
