#include "eva/sim/original_profile.h"

#include <limits>

namespace eva {

void ApplyOriginalProfile(FlightOptions* o) {
  HighLevelMpccOptions& m = o->mpcc;
  m.progress_term = MpccProgressTerm::kLinearReward;
  m.progress_weight = 0.001;
  m.restart_theta_at_nearest_sample = true;
  m.theta_lead_s = 0.4;
  m.theta_range_weight = 100.0;
  m.theta_end_margin_s = 1.0;
  m.max_progress_rate = std::numeric_limits<double>::infinity();
  m.per_axis_limits = true;
  m.quadratic_limits = true;
  m.easa_degenerate_below = 1e-3;
  m.absolute_distance_gates = true;
  m.warm_start = MpccWarmStart::kUnshiftedJerks;
  m.reset_theta_jerk = 20.0;
  m.max_evaluations = 200;
  m.max_iterations = 200;
  m.stall_speed_mps = 0.0;
  m.restart_when_plan_enters_obstacle = false;
  o->reference.interpolation = Interpolation::kTrilinearDiagonalHessian;
  o->reference.astar.heuristic_weight = 1.0;
  o->reference.repeat_guide_vertices = true;
  o->replan_when_plan_enters_obstacle = false;
  o->goal_max_speed_mps = std::numeric_limits<double>::infinity();
}

}  // namespace eva
