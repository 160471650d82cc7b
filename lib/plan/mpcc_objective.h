// The High-level MPCC's objective over its control points, internal to the
// planning layer: the residual blocks of mpcc_residuals.h for every knot and
// interval of the horizon, built once per solver and evaluated directly
// (sum of squared residuals and its gradient, J^T r), without assembling a
// ceres::Problem on every evaluation of the line search.
#pragma once

#include <ceres/cost_function.h>

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "eva/map/esdf_interpolator.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/plan/reference_trajectory.h"
#include "knot_residual.h"
#include "mpcc_residuals.h"

namespace eva::internal {

// The EASA parameters of the options.
EasaParameters EasaParametersOf(const HighLevelMpccOptions& options);

// The objective's terms, in the paper's order (the limits, and the released
// code's theta range, are all f_d: feasibility).
enum MpccTerm { kTracking = 0, kProgress, kEasa, kCollision, kFeasibility, kNumTerms };
// "tracking", "progress", "easa", "collision", "feasibility".
const char* MpccTermName(MpccTerm term);

class MpccObjective {
 public:
  // Holds pointers to the field and the reference, which must outlive it.
  MpccObjective(const EsdfInterpolator* field, const ReferenceTrajectory* reference,
                const HighLevelMpccOptions& options);

  // The objective (paper units: the weighted sum of squared residuals) at the
  // control points c_{-1} .. c_{N+1}. When `gradient` is not null it receives
  // d objective / d control point for every control point; when `terms` is
  // not null, each term's share. Returns false if a block fails.
  bool Evaluate(const std::vector<Eigen::Vector4d>& control_points,
                std::vector<Eigen::Vector4d>* gradient, double terms[kNumTerms]) const;

  // The interval of the theta range term (options.theta_range_weight), for
  // the next solves.
  void SetProgressRange(double lo, double hi) { range_ = {lo, hi}; }

 private:
  // The blocks of one knot, in the order they are evaluated (the order of
  // their sums): each through its own class, so that a block costs no call
  // (knot_residual.h), not up to five virtual ones.
  struct KnotTerms {
    int first_control_point;  // Of its 3.
    const MpccTrackingResidual* tracking;
    const MpccProgressResidual* progress;
    const MpccCollisionResidual* collision;
    const MpccEasaResidual* easa;  // Null without EASA.
    const MpccKnotLimitResidual* limits;
    const MpccProgressRangeResidual* range;  // Null without the theta range term.
  };
  const EsdfInterpolator* field_;
  double derivatives_below_m_;                                // MemoizedField's.
  std::vector<std::unique_ptr<MemoizedField>> fields_;        // One per knot.
  std::vector<std::unique_ptr<ceres::CostFunction>> blocks_;  // Owns every block.
  // Per knot (its state and the chain rule once for all its terms).
  std::vector<KnotTerms> knots_;
  // The blocks on intervals (the jerk limits), evaluated on the jerk.
  struct JerkBlock {
    const MpccJerkLimitResidual* term;
    int first_control_point;  // Of its 4.
  };
  std::vector<JerkBlock> jerk_blocks_;
  KnotWeights weights_;
  std::array<double, 4> jerk_weights_;  // JerkWeights(dt).
  ProgressRange range_;                 // Read by the theta range blocks.
  int max_residuals_ = 0;
  // Scratch of Evaluate, kept to avoid allocating in the line search's loop
  // (so, like MemoizedField, one objective serves one thread).
  mutable std::vector<double> residuals_, jacobians_;
  mutable std::vector<MpccKnot> knot_states_;  // Per knot.
  mutable std::vector<Eigen::Vector3d> positions_m_;
  mutable std::vector<DistanceSample> samples_;
  mutable std::vector<Eigen::Vector3d> velocities_mps_;  // With EASA.
  mutable std::vector<EasaValue> easa_;                  // EvaluateEasaResiduals'.
};

}  // namespace eva::internal
