#include "mpcc_objective.h"

#include <cmath>

namespace eva::internal {

EasaParameters EasaParametersOf(const HighLevelMpccOptions& o) {
  EasaParameters easa;
  easa.alpha = o.easa_alpha;
  easa.speed_threshold_mps = o.speed_threshold_mps;
  easa.distance_threshold_m = o.easa_distance_m;
  easa.degenerate_below = o.easa_degenerate_below;
  easa.absolute_gate = o.absolute_distance_gates;
  return easa;
}

const char* MpccTermName(MpccTerm term) {
  static constexpr const char* kNames[kNumTerms] = {"tracking", "progress", "easa", "collision",
                                                    "feasibility"};
  return term >= 0 && term < kNumTerms ? kNames[term] : "unknown";
}

MpccObjective::MpccObjective(const EsdfInterpolator* field, const ReferenceTrajectory* reference,
                             const HighLevelMpccOptions& o)
    : field_(field),
      // The collision and EASA terms vanish, with their derivatives, beyond
      // their distance thresholds.
      derivatives_below_m_(o.use_easa ? std::max(o.collision_threshold_m, o.easa_distance_m)
                                      : o.collision_threshold_m),
      weights_(o.dt_s),
      jerk_weights_(JerkWeights(o.dt_s)) {
  const double dt = o.dt_s;
  MpccLimits limits;
  limits.max_speed_mps = o.max_speed_mps;
  limits.max_acceleration_mps2 = o.max_acceleration_mps2;
  limits.max_jerk_mps3 = o.max_jerk_mps3;
  limits.max_progress_rate = o.max_progress_rate;
  limits.per_axis = o.per_axis_limits;
  limits.quadratic = o.quadratic_limits;
  const EasaParameters easa = EasaParametersOf(o);
  const auto add = [&](auto* cost) {
    blocks_.emplace_back(cost);
    max_residuals_ = std::max(max_residuals_, cost->num_residuals());
    return cost;
  };
  // Knot i (1..N) is control points c_{i-1}, c_i, c_{i+1}, stored from index i.
  for (int i = 1; i <= o.horizon; ++i) {
    fields_.push_back(std::make_unique<MemoizedField>(field, derivatives_below_m_));
    const MemoizedField* knot_field = fields_.back().get();
    KnotTerms k{};
    k.first_control_point = i;
    k.tracking = add(new MpccTrackingResidual(reference, o.tracking_weight, dt));
    k.progress = add(new MpccProgressResidual(o.max_progress_rate, o.progress_weight, dt,
                                              o.progress_term == MpccProgressTerm::kLinearReward));
    k.collision = add(new MpccCollisionResidual(knot_field, o.collision_threshold_m,
                                                o.collision_weight, dt, o.absolute_distance_gates));
    if (o.use_easa) k.easa = add(new MpccEasaResidual(knot_field, easa, o.easa_weight, dt));
    k.limits = add(new MpccKnotLimitResidual(limits, o.feasibility_weight, dt));
    if (o.theta_range_weight > 0.0) {
      k.range = add(new MpccProgressRangeResidual(&range_, o.theta_range_weight, dt));
    }
    knots_.push_back(k);
  }
  // Interval i (0..N-1) is control points c_{i-1} .. c_{i+2}, from index i.
  for (int i = 0; i < o.horizon; ++i) {
    jerk_blocks_.push_back({add(new MpccJerkLimitResidual(limits, o.feasibility_weight, dt)), i});
  }
}

namespace {

// Adds one knot term at `knot` to the objective: its share to terms[kind]
// and, when `d_state` is not null, its 2 J^T r (J for a linear term) to
// d_state. r and jac are scratch for its residuals and their Jacobian.
// False if a residual is not finite.
template <typename Term>
bool AddKnotTerm(const Term& term, MpccTerm kind, const MpccKnot& knot, double* r, double* jac,
                 double* terms, double* d_state) {
  constexpr int m = Term::kKnotResiduals;
  // The limits are inactive at many knots: their residuals first, and their
  // Jacobian only where one is not zero. The residuals are the same either
  // way.
  const bool probe = d_state != nullptr && kind == kFeasibility;
  const bool want_jacobian = d_state != nullptr && !probe;
  if (!term.EvaluateAtKnot(knot, r, want_jacobian ? jac : nullptr)) return false;
  if (term.linear()) {  // Adds its residual itself: r and J.
    if (!std::isfinite(r[0])) return false;
    if (terms != nullptr) terms[kind] += r[0];
    if (d_state != nullptr) {
      const double one = 1.0;
      term.AddRows(&one, jac, d_state);
    }
    return true;
  }
  double sum = 0.0;
  for (int k = 0; k < m; ++k) sum += r[k] * r[k];
  if (!std::isfinite(sum)) return false;
  if (terms != nullptr) terms[kind] += sum;
  if (d_state == nullptr || sum == 0.0) return true;
  if (probe && !term.EvaluateAtKnot(knot, r, jac)) return false;
  // d_state += 2 J^T r, row by row (J is m x 12, row-major), in the term's
  // columns: the others hold what an earlier term left there.
  for (int k = 0; k < m; ++k) r[k] *= 2.0;
  term.AddRows(r, jac, d_state);
  return true;
}

// A knot's EASA term from its value, which EvaluateEasaResiduals computed
// for every knot at once, as AddKnotTerm takes a term.
struct EasaAtValue {
  static constexpr int kKnotResiduals = MpccEasaResidual::kKnotResiduals;
  const MpccEasaResidual& term;
  const EasaValue& value;
  bool linear() const { return false; }
  bool EvaluateAtKnot(const MpccKnot&, double* r, double* d_state) const {
    term.EvaluateAtValue(value, r, d_state);
    return true;
  }
  void AddRows(const double* scales, const double* d_state, double state[12]) const {
    term.AddRows(scales, d_state, state);
  }
};

}  // namespace

bool MpccObjective::Evaluate(const std::vector<Eigen::Vector4d>& cp,
                             std::vector<Eigen::Vector4d>* gradient,
                             double terms[kNumTerms]) const {
  if (gradient != nullptr) gradient->assign(cp.size(), Eigen::Vector4d::Zero());
  if (terms != nullptr) std::fill(terms, terms + kNumTerms, 0.0);
  residuals_.resize(max_residuals_);
  jacobians_.resize(static_cast<size_t>(max_residuals_) * 12);  // One knot term's.
  double* r = residuals_.data();
  double* jac = jacobians_.data();
  // Every knot's state, and the field at every knot in one batch (the
  // knots' MemoizedFields then hold what their terms ask for).
  const int num_knots = static_cast<int>(knots_.size());
  knot_states_.resize(num_knots);
  positions_m_.resize(num_knots);
  samples_.resize(num_knots);
  for (int i = 0; i < num_knots; ++i) {
    const int first = knots_[i].first_control_point;
    knot_states_[i] = KnotAt(weights_, cp[first], cp[first + 1], cp[first + 2]);
    positions_m_[i] = knot_states_[i].p.head<3>();
  }
  field_->EvaluateMany(positions_m_.data(), num_knots, derivatives_below_m_, samples_.data());
  for (int i = 0; i < num_knots; ++i) fields_[i]->Remember(positions_m_[i], samples_[i]);
  // EASA at every knot in one batch too.
  if (!knots_.empty() && knots_.front().easa != nullptr) {
    velocities_mps_.resize(num_knots);
    easa_.resize(num_knots);
    for (int i = 0; i < num_knots; ++i) velocities_mps_[i] = knot_states_[i].v.head<3>();
    EvaluateEasaResiduals(samples_.data(), velocities_mps_.data(), num_knots,
                          knots_.front().easa->parameters(), easa_.data());
  }
  // Per knot: every term on it, the chain rule once.
  for (int i = 0; i < num_knots; ++i) {
    const KnotTerms& k = knots_[i];
    const int first = k.first_control_point;
    const MpccKnot& knot = knot_states_[i];
    Eigen::Matrix<double, 12, 1> d_state = Eigen::Matrix<double, 12, 1>::Zero();
    double* d = gradient != nullptr ? d_state.data() : nullptr;
    const bool ok =
        AddKnotTerm(*k.tracking, kTracking, knot, r, jac, terms, d) &&
        AddKnotTerm(*k.progress, kProgress, knot, r, jac, terms, d) &&
        AddKnotTerm(*k.collision, kCollision, knot, r, jac, terms, d) &&
        (k.easa == nullptr ||
         AddKnotTerm(EasaAtValue{*k.easa, easa_[i]}, kEasa, knot, r, jac, terms, d)) &&
        AddKnotTerm(*k.limits, kFeasibility, knot, r, jac, terms, d) &&
        (k.range == nullptr || AddKnotTerm(*k.range, kFeasibility, knot, r, jac, terms, d));
    if (!ok) return false;
    if (gradient == nullptr) continue;
    for (int b = 0; b < 3; ++b) {
      (*gradient)[first + b] += d_state.segment<4>(0) * weights_.p[b] +
                                d_state.segment<4>(4) * weights_.v[b] +
                                d_state.segment<4>(8) * weights_.a[b];
    }
  }
  // The jerk limits: the jerk of each interval from its four control points,
  // the residuals on it, and the chain rule back.
  MpccJerkLimitResidual::JerkJacobian d_jerk;
  for (const JerkBlock& block : jerk_blocks_) {
    const int first = block.first_control_point;
    const Eigen::Vector3d jerk =
        IntervalJerk(jerk_weights_, cp[first], cp[first + 1], cp[first + 2], cp[first + 3]);
    block.term->EvaluateAtJerk(jerk, r, gradient != nullptr ? &d_jerk : nullptr);
    const double sum = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    if (!std::isfinite(sum)) return false;
    if (terms != nullptr) terms[kFeasibility] += sum;
    if (gradient == nullptr || sum == 0.0) continue;
    const Eigen::Vector3d g = 2.0 * d_jerk.transpose() * Eigen::Map<const Eigen::Vector3d>(r);
    for (int b = 0; b < 4; ++b) (*gradient)[first + b].head<3>() += jerk_weights_[b] * g;
  }
  return true;
}

}  // namespace eva::internal
