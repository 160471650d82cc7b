// Base of the High-level MPCC's per-knot residual blocks, internal to the
// planning layer.
//
// The horizon is parameterized by uniform cubic B-spline control points
// (jerk_bspline.h), one 4-vector (x, y, z, theta) per control point; the state
// at knot i depends on c_{i-1}, c_i, c_{i+1} only. A term implements
// EvaluateKnot: its residuals and their derivatives with respect to the knot's
// position, velocity and acceleration (4 channels each); this class applies
// the chain rule through the constant B-spline weights, so every term has an
// analytic Jacobian with respect to its three parameter blocks.
#pragma once

#include <ceres/sized_cost_function.h>

#include <Eigen/Core>

#include "eva/plan/jerk_bspline.h"

namespace eva::internal {

// The state of all four channels at one knot.
struct MpccKnot {
  Eigen::Vector4d p, v, a;  // (x, y, z, theta) and their derivatives.
};

// The state of all four channels at a knot from its control points c_{i-1},
// c_i, c_{i+1}: the formulas of jerk_bspline.h as products with the
// precomputed weights (no divisions in the objective's inner loop).
inline MpccKnot KnotAt(const KnotWeights& w, const Eigen::Vector4d& c_prev,
                       const Eigen::Vector4d& c, const Eigen::Vector4d& c_next) {
  MpccKnot k;
  k.p = w.p[0] * c_prev + w.p[1] * c + w.p[2] * c_next;
  k.v = w.v[0] * c_prev + w.v[2] * c_next;  // w.v[1] is zero.
  k.a = w.a[0] * c_prev + w.a[1] * c + w.a[2] * c_next;
  return k;
}

// kFirstColumn, kColumns: the columns of d_state, [kFirstColumn, kFirstColumn
// + kColumns), the derived term's EvaluateKnot writes, the same for every row.
//
// `Term` is the derived class (CRTP), which defines, as a friend of this
// class (or public),
//   bool EvaluateKnot(const MpccKnot& knot, double* residuals,
//                     StateJacobianMap* d_state) const;
// filling the residuals and, when `d_state` is not null, their derivatives
// (zero-initialized), in columns [kFirstColumn, kFirstColumn + kColumns)
// only; false only on a programming error. It is called statically, not
// through a vtable: an evaluator that computes a knot's state once for all of
// its terms and applies the chain rule once (mpcc_objective.h) gets
// EvaluateAtKnot, AddRows and the term's own EvaluateKnot inlined, with no
// call per block (Ceres' Evaluate stays the one virtual entry).
template <typename Term, int kResiduals, int kFirstColumn = 0, int kColumns = 12>
class KnotResidual : public ceres::SizedCostFunction<kResiduals, 4, 4, 4> {
 public:
  // d residuals / d (p, v, a): columns 0-3 p, 4-7 v, 8-11 a.
  using StateJacobian = Eigen::Matrix<double, kResiduals, 12, Eigen::RowMajor>;
  // The terms write it in place: into the evaluator's buffer or a local.
  using StateJacobianMap = Eigen::Map<StateJacobian>;

  explicit KnotResidual(double dt_s) : weights_(dt_s) {}

  // The term at a knot given directly by its state (for other
  // parameterizations of the same objective, e.g. condensed jerk inputs).
  bool EvaluateAt(const MpccKnot& knot, double* residuals, StateJacobian* d_state) const {
    if (d_state == nullptr) return term().EvaluateKnot(knot, residuals, nullptr);
    d_state->setZero();
    StateJacobianMap d(d_state->data());
    return term().EvaluateKnot(knot, residuals, &d);
  }

  static constexpr int kFirstStateColumn = kFirstColumn, kStateColumns = kColumns;
  static constexpr int kKnotResiduals = kResiduals;
  // A linear term adds its one residual itself to the objective, not its
  // square (the progress reward of the original planner's form); a derived
  // term that can be linear hides this.
  bool linear() const { return false; }
  // Residuals at the knot and, when `d_state` is not null, their derivatives
  // with respect to (p, v, a): kResiduals x 12, row-major, written in the
  // term's columns only (the others are left as they were).
  [[gnu::always_inline]] bool EvaluateAtKnot(const MpccKnot& knot, double* residuals,
                                             double* d_state) const {
    if (d_state == nullptr) return term().EvaluateKnot(knot, residuals, nullptr);
    StateJacobianMap d(d_state);
    d.template middleCols<kColumns>(kFirstColumn).setZero();
    return term().EvaluateKnot(knot, residuals, &d);
  }
  // state += scales[k] x row k of `d_state` (as EvaluateAtKnot wrote it), for
  // every row k whose scale is not zero, in the term's columns only: how an
  // objective adds 2 J^T r (scales 2 r) or, for a linear term, J (scale 1).
  void AddRows(const double* scales, const double* d_state, double state[12]) const {
    using Span = Eigen::Matrix<double, kColumns, 1>;
    Eigen::Map<Span> sum(state + kFirstColumn);
    for (int k = 0; k < kResiduals; ++k) {
      if (scales[k] == 0.0) continue;
      sum += scales[k] * Eigen::Map<const Span>(d_state + 12 * k + kFirstColumn);
    }
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const final {
    using Point = Eigen::Map<const Eigen::Vector4d>;
    const MpccKnot knot =
        KnotAt(weights_, Point(parameters[0]), Point(parameters[1]), Point(parameters[2]));
    StateJacobian d_state = StateJacobian::Zero();
    StateJacobianMap d(d_state.data());
    const bool want_jacobians = jacobians != nullptr;
    if (!term().EvaluateKnot(knot, residuals, want_jacobians ? &d : nullptr)) return false;
    if (!want_jacobians) return true;
    for (int b = 0; b < 3; ++b) {
      if (jacobians[b] == nullptr) continue;
      Eigen::Map<Eigen::Matrix<double, kResiduals, 4, Eigen::RowMajor>> j(jacobians[b]);
      j = d_state.template leftCols<4>() * weights_.p[b] +
          d_state.template middleCols<4>(4) * weights_.v[b] +
          d_state.template rightCols<4>() * weights_.a[b];
    }
    return true;
  }

 private:
  const Term& term() const { return static_cast<const Term&>(*this); }
  KnotWeights weights_;
};

}  // namespace eva::internal
