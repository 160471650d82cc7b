// SddmGovernor: the SDDM path-following controller (Li, Arslan, Atanasov,
// "Fast and Safe Path-Following Control using a State-Dependent Directional
// Metric", ICRA 2020), the baseline of the paper's benchmark, in 3-D, as a
// LocalPlanner that follows the same reference as the MPCC.
//
// State: the robot's position x_r and velocity, and a governor x_g on the
// reference. Each step of dt:
//   robot:     x_r'' = -2 k_v (x_r - x_g) - zeta x_r'   (exact solution with
//              the governor held over the step, damped_error_bound.h)
//   metric:    Q = Q(x_g - x_r) (directional_metric.h)
//   bound:     eta_max = max_t e^T Q e for e = x_r - x_g, governor frozen
//   margin:    Delta E = (d_Q(x_g, obstacles) - sqrt(c2) margin_m)^2 - eta_max
//              with d_Q exact over the known map's occupied voxels
//              (obstacle_distance_index.h)
//   goal:      x_bar_g = the farthest reference point such that the
//              reference from x_g to it stays inside the ellipsoid
//              {x : (x - x_g)^T Q (x - x_g) <= Delta E}; x_bar_g = x_g when
//              Delta E <= 0 (the governor halts)
//   governor:  moves towards x_bar_g at the speed k_g |x_bar_g - x_g| of the
//              original's x_g' = -k_g (x_g - x_bar_g), capped at
//              max_speed_mps.
// Where eva departs from the original, and why:
//   - the governor moves along the reference (by arc length) rather than on
//     the chord to x_bar_g: on a curved reference the chord leaves the path
//     (the two agree on straight segments); the contract is that the
//     governor never leaves the path;
//   - the governor's speed is capped at max_speed_mps, so that both
//     planners fly under the same 3 m/s limit;
//   - gain_scale s scales time: k_v s^2, zeta s, k_g s (the authors' gains
//     1, 2 sqrt(2), 1 are for a slow ground robot: at 3 m/s the robot would
//     trail its governor by zeta v / (2 k_v) = 4.2 m).
// The horizon is the closed loop simulated N steps ahead with the known map
// as it is now. The plan's jerk on each step is the change of acceleration
// over it. The reference is followed by its progress theta (reference
// seconds): the knots' theta is the governor's.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "eva/map/occupancy_grid.h"
#include "eva/plan/directional_metric.h"
#include "eva/plan/local_planner.h"
#include "eva/plan/obstacle_distance_index.h"

namespace eva {

struct SddmOptions {
  DirectionalMetric metric;             // c1 = 1, c2 = 4 (the authors' defaults).
  double position_gain = 1.0;           // k_v (1/s^2).
  double damping = 2.8284271247461903;  // zeta = 2 sqrt(2) (1/s): critically damped.
  double governor_gain = 1.0;           // k_g (1/s).
  double gain_scale = 3.0;              // s: time scale of the three gains.
  double max_speed_mps = 3.0;           // Cap on the governor's speed.
  double margin_m = 0.1;                // Taken off d_Q: voxel centres vs faces.
  double max_range_m = 5.0;             // Obstacles looked for (the sensing range).
  int horizon = 40;
  double dt_s = 0.05;
  bool IsValid(std::string* error) const;
  double kp() const { return 2.0 * position_gain * gain_scale * gain_scale; }
  double kd() const { return damping * gain_scale; }
  double kg() const { return governor_gain * gain_scale; }
};

// One step's governor quantities (for the tests and the plan's report).
struct SddmStep {
  double eta_max = 0.0;        // m^2 (Q units).
  double q_distance_m = 0.0;   // d_Q from the governor.
  double energy_margin = 0.0;  // Delta E.
  double goal_theta_s = 0.0;   // x_bar_g's progress.
  bool halted = false;         // Delta E <= 0.
};

class SddmGovernor : public LocalPlanner {
 public:
  // Holds references to the known map and the reference. Throws eva::Error
  // for invalid options.
  SddmGovernor(const OccupancyGrid& known_map, const ReferenceTrajectory& reference,
               const SddmOptions& options);

  // Status converged; the message says whether the governor halted.
  LocalPlanSummary Solve(const MpccState& initial) override;
  std::vector<MpccKnotSample> Horizon() const override { return horizon_; }
  // The new reference starts where the old governor projects onto it (its
  // nearest knot), so the governor is not pulled back to the vehicle.
  double SetReference(const ReferenceTrajectory& reference, double theta_reached_s,
                      const Eigen::Vector3d& progress_point_m) override;
  void ResetWarmStart() override {}
  void MapChanged() override { index_.Update(*known_map_); }

  // The governor's step from robot state (x_r, v_r) with the governor at
  // theta_s: the quantities above and the governor's next progress.
  SddmStep Evaluate(const Eigen::Vector3d& robot_m, const Eigen::Vector3d& robot_velocity_mps,
                    double theta_s, int* points_checked = nullptr) const;
  double AdvanceGovernor(double theta_s, const SddmStep& step) const;
  const std::vector<SddmStep>& steps() const { return steps_; }  // Of the last solve.

 private:
  double FarthestInside(double theta_s, const Eigen::Matrix3d& q, double energy) const;

  const OccupancyGrid* known_map_;
  const ReferenceTrajectory* reference_;
  SddmOptions options_;
  ObstacleDistanceIndex index_;
  std::vector<MpccKnotSample> horizon_;
  std::vector<SddmStep> steps_;
};

}  // namespace eva
