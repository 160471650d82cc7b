#include "condensed_mpcc_reference.h"

#include <chrono>
#include <cmath>
#include <memory>
#include <nlopt.hpp>

#include "mpcc_objective.h"
#include "mpcc_residuals.h"

namespace eva::test {

using internal::MpccKnot;

struct CondensedMpccReference::Terms {
  internal::MemoizedField field;
  internal::MpccTrackingResidual tracking;
  internal::MpccProgressResidual progress;
  internal::MpccCollisionResidual collision;
  internal::MpccEasaResidual easa;
  internal::MpccKnotLimitResidual limits;
  internal::MpccLimits jerk_limits;
  bool use_easa;
  double sqrt_feasibility_weight;
  Terms(const EsdfInterpolator& f, const ReferenceTrajectory& r, const HighLevelMpccOptions& o,
        const internal::MpccLimits& l)
      : field(&f, HUGE_VAL),  // Every derivative everywhere: no shortcut shared with eva's.
        tracking(&r, o.tracking_weight, o.dt_s),
        progress(o.max_progress_rate, o.progress_weight, o.dt_s),
        collision(&field, o.collision_threshold_m, o.collision_weight, o.dt_s),
        easa(&field, internal::EasaParametersOf(o), o.easa_weight, o.dt_s),
        limits(l, o.feasibility_weight, o.dt_s),
        jerk_limits(l),
        use_easa(o.use_easa),
        sqrt_feasibility_weight(std::sqrt(o.feasibility_weight)) {}
};

namespace {

internal::MpccLimits LimitsOf(const HighLevelMpccOptions& o) {
  internal::MpccLimits l;
  l.max_speed_mps = o.max_speed_mps;
  l.max_acceleration_mps2 = o.max_acceleration_mps2;
  l.max_jerk_mps3 = o.max_jerk_mps3;
  l.max_progress_rate = o.max_progress_rate;
  l.per_axis = o.per_axis_limits;
  return l;
}

// Adds r^2 of a knot term to the cost and 2 r^T dr/dstate to the state gradient.
template <typename Term>
void AddKnotTerm(const Term& term, const MpccKnot& knot, double* cost,
                 Eigen::Matrix<double, 12, 1>* g) {
  constexpr int m = Term::StateJacobian::RowsAtCompileTime;
  double r[m];
  typename Term::StateJacobian d;
  term.EvaluateAt(knot, r, g != nullptr ? &d : nullptr);
  const Eigen::Map<const Eigen::Matrix<double, m, 1>> rv(r);
  *cost += rv.squaredNorm();
  if (g != nullptr) *g += 2.0 * d.transpose() * rv;
}

}  // namespace

CondensedMpccReference::CondensedMpccReference(const EsdfInterpolator& field,
                                               const ReferenceTrajectory& reference,
                                               const HighLevelMpccOptions& options)
    : terms_(new Terms(field, reference, options, LimitsOf(options))), options_(options) {
  // Eq. (A): row i (knot i = 1..N), column j (input j = 0..N-1) is
  // A_3^(i-1-j) B_3 for j < i; per state component.
  const int n = options.horizon;
  const double dt = options.dt_s;
  a_p_ = a_v_ = a_a_ = Eigen::MatrixXd::Zero(n, n);
  Eigen::Matrix3d a3;
  a3 << 1, dt, 0.5 * dt * dt, 0, 1, dt, 0, 0, 1;
  const Eigen::Vector3d b3(dt * dt * dt / 6.0, 0.5 * dt * dt, dt);
  std::vector<Eigen::Vector3d> power_b(n);  // A_3^k B_3.
  power_b[0] = b3;
  for (int k = 1; k < n; ++k) power_b[k] = a3 * power_b[k - 1];
  for (int i = 1; i <= n; ++i)
    for (int j = 0; j < i; ++j) {
      a_p_(i - 1, j) = power_b[i - 1 - j][0];
      a_v_(i - 1, j) = power_b[i - 1 - j][1];
      a_a_(i - 1, j) = power_b[i - 1 - j][2];
    }
}

CondensedMpccReference::~CondensedMpccReference() { delete terms_; }

double CondensedMpccReference::Cost(const MpccState& s0, const std::vector<Eigen::Vector4d>& u,
                                    std::vector<Eigen::Vector4d>* gradient) const {
  const int n = options_.horizon;
  const double dt = options_.dt_s;
  // Eq. (B): the free response A_3^i s_0, plus A U.
  Eigen::MatrixXd uc(n, 4);
  for (int j = 0; j < n; ++j) uc.row(j) = u[j].transpose();
  const Eigen::MatrixXd p = a_p_ * uc, v = a_v_ * uc, a = a_a_ * uc;
  Eigen::Vector4d p0, v0, a0;
  p0 << s0.position_m, s0.theta_s;
  v0 << s0.velocity_mps, s0.theta_rate;
  a0 << s0.acceleration_mps2, s0.theta_acceleration;
  double cost = 0.0;
  Eigen::MatrixXd gp = Eigen::MatrixXd::Zero(n, 4), gv = gp, ga = gp;
  for (int i = 1; i <= n; ++i) {
    const double t = i * dt;
    MpccKnot k;
    k.p = p0 + t * v0 + 0.5 * t * t * a0 + p.row(i - 1).transpose();
    k.v = v0 + t * a0 + v.row(i - 1).transpose();
    k.a = a0 + a.row(i - 1).transpose();
    Eigen::Matrix<double, 12, 1> g = Eigen::Matrix<double, 12, 1>::Zero();
    Eigen::Matrix<double, 12, 1>* gptr = gradient != nullptr ? &g : nullptr;
    AddKnotTerm(terms_->tracking, k, &cost, gptr);
    AddKnotTerm(terms_->progress, k, &cost, gptr);
    AddKnotTerm(terms_->collision, k, &cost, gptr);
    if (terms_->use_easa) AddKnotTerm(terms_->easa, k, &cost, gptr);
    AddKnotTerm(terms_->limits, k, &cost, gptr);
    gp.row(i - 1) = g.segment<4>(0).transpose();
    gv.row(i - 1) = g.segment<4>(4).transpose();
    ga.row(i - 1) = g.segment<4>(8).transpose();
  }
  // The jerk limits act on the inputs themselves.
  Eigen::MatrixXd gu = Eigen::MatrixXd::Zero(n, 4);
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d jerk = u[j].head<3>();
    const internal::MpccLimits& l = terms_->jerk_limits;
    for (int k = 0; k < (l.per_axis ? 3 : 1); ++k) {
      const double value = l.per_axis ? jerk[k] : jerk.norm();
      const internal::LimitValue lv =
          internal::CubicLimit(value, l.per_axis ? -l.max_jerk_mps3 : -1.0, l.max_jerk_mps3,
                               terms_->sqrt_feasibility_weight);
      cost += lv.residual * lv.residual;
      if (gradient == nullptr || lv.residual == 0.0) continue;
      if (l.per_axis) {
        gu(j, k) += 2.0 * lv.residual * lv.derivative;
      } else {
        gu.row(j).head<3>() += (2.0 * lv.residual * lv.derivative / value) * jerk.transpose();
      }
    }
  }
  if (gradient != nullptr) {
    const Eigen::MatrixXd total =
        a_p_.transpose() * gp + a_v_.transpose() * gv + a_a_.transpose() * ga + gu;
    gradient->resize(n);
    for (int j = 0; j < n; ++j) (*gradient)[j] = total.row(j).transpose();
  }
  return cost;
}

CondensedMpccReference::Result CondensedMpccReference::Solve(const MpccState& initial,
                                                             std::vector<Eigen::Vector4d>* jerks) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = options_.horizon;
  struct Data {
    const CondensedMpccReference* self;
    const MpccState* initial;
    int evaluations = 0;
  } data{this, &initial};
  nlopt::opt opt(nlopt::LD_LBFGS, 4 * n);
  opt.set_vector_storage(16);
  opt.set_ftol_rel(options_.function_tolerance);
  opt.set_maxeval(options_.max_iterations * 5);
  opt.set_maxtime(options_.max_time_s);
  opt.set_min_objective(
      [](unsigned size, const double* x, double* grad, void* raw) {
        auto* d = static_cast<Data*>(raw);
        ++d->evaluations;
        std::vector<Eigen::Vector4d> u(size / 4), g;
        for (unsigned j = 0; j < size / 4; ++j) u[j] = Eigen::Map<const Eigen::Vector4d>(x + 4 * j);
        const double cost = d->self->Cost(*d->initial, u, grad != nullptr ? &g : nullptr);
        if (grad != nullptr) {
          for (unsigned j = 0; j < size / 4; ++j) {
            Eigen::Map<Eigen::Vector4d> out(grad + 4 * j);
            out = g[j];
          }
        }
        return cost;
      },
      &data);
  std::vector<double> x(4 * n);
  for (int j = 0; j < n; ++j) {
    Eigen::Map<Eigen::Vector4d> xj(&x[4 * j]);
    xj = (*jerks)[j];
  }
  Result result;
  result.initial_cost = Cost(initial, *jerks, nullptr);
  double best = result.initial_cost;
  try {
    opt.optimize(x, best);
  } catch (const std::exception&) {
    // NLopt throws on round-off limited progress; x holds its last point.
  }
  for (int j = 0; j < n; ++j) (*jerks)[j] = Eigen::Map<const Eigen::Vector4d>(&x[4 * j]);
  result.final_cost = Cost(initial, *jerks, nullptr);
  result.evaluations = data.evaluations;
  result.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace eva::test
