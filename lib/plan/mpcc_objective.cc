#include "plan/mpcc_objective.h"

#include <cmath>

namespace eva::internal {

EasaParameters EasaParametersOf(const HighLevelMpccOptions& o) {
  EasaParameters easa;
  easa.alpha = o.easa_alpha;
  easa.speed_threshold_mps = o.speed_threshold_mps;
  easa.distance_threshold_m = o.easa_distance_m;
  return easa;
}

MpccObjective::MpccObjective(const EsdfInterpolator* field, const ReferenceTrajectory* reference,
                             const HighLevelMpccOptions& o) {
  const double dt = o.dt_s;
  MpccLimits limits;
  limits.max_speed_mps = o.max_speed_mps;
  limits.max_acceleration_mps2 = o.max_acceleration_mps2;
  limits.max_jerk_mps3 = o.max_jerk_mps3;
  limits.max_progress_rate = o.max_progress_rate;
  limits.per_axis = o.per_axis_limits;
  const EasaParameters easa = EasaParametersOf(o);
  const auto add = [&](ceres::CostFunction* cost, int first, MpccTerm term) {
    blocks_.push_back({std::unique_ptr<ceres::CostFunction>(cost), first, term});
    max_residuals_ = std::max(max_residuals_, cost->num_residuals());
  };
  // Knot i (1..N) is control points c_{i-1}, c_i, c_{i+1}, stored from index i.
  for (int i = 1; i <= o.horizon; ++i) {
    fields_.push_back(std::make_unique<MemoizedField>(field));
    const MemoizedField* knot_field = fields_.back().get();
    add(new MpccTrackingResidual(reference, o.tracking_weight, dt), i, kTracking);
    add(new MpccProgressResidual(o.max_progress_rate, o.progress_weight, dt), i, kProgress);
    add(new MpccCollisionResidual(knot_field, o.collision_threshold_m, o.collision_weight, dt), i,
        kCollision);
    if (o.use_easa) add(new MpccEasaResidual(knot_field, easa, o.easa_weight, dt), i, kEasa);
    add(new MpccKnotLimitResidual(limits, o.feasibility_weight, dt), i, kFeasibility);
  }
  // Interval i (0..N-1) is control points c_{i-1} .. c_{i+2}, from index i.
  for (int i = 0; i < o.horizon; ++i) {
    add(new MpccJerkLimitResidual(limits, o.feasibility_weight, dt), i, kFeasibility);
  }
}

bool MpccObjective::Evaluate(const std::vector<Eigen::Vector4d>& cp,
                             std::vector<Eigen::Vector4d>* gradient,
                             double terms[kNumTerms]) const {
  if (gradient != nullptr) gradient->assign(cp.size(), Eigen::Vector4d::Zero());
  if (terms != nullptr) std::fill(terms, terms + kNumTerms, 0.0);
  residuals_.resize(max_residuals_);
  jacobians_.resize(4 * static_cast<size_t>(max_residuals_) * 4);
  std::vector<double>& residuals = residuals_;
  std::vector<double>& jacobian_storage = jacobians_;
  for (const Block& block : blocks_) {
    const int parameters = static_cast<int>(block.cost->parameter_block_sizes().size());
    const double* values[4];
    double* jacobians[4];
    for (int b = 0; b < parameters; ++b) {
      values[b] = cp[block.first_control_point + b].data();
      jacobians[b] = jacobian_storage.data() + b * 4 * max_residuals_;
    }
    if (!block.cost->Evaluate(values, residuals.data(),
                              gradient != nullptr ? jacobians : nullptr)) {
      return false;
    }
    const int m = block.cost->num_residuals();
    double sum = 0.0;
    for (int k = 0; k < m; ++k) sum += residuals[k] * residuals[k];
    if (!std::isfinite(sum)) return false;
    if (terms != nullptr) terms[block.term] += sum;
    if (gradient == nullptr) continue;
    const Eigen::Map<const Eigen::VectorXd> r(residuals.data(), m);
    for (int b = 0; b < parameters; ++b) {
      const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor>> j(
          jacobians[b], m, 4);
      (*gradient)[block.first_control_point + b] += 2.0 * j.transpose() * r;
    }
  }
  return true;
}

}  // namespace eva::internal
