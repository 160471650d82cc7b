// LocalPlanner: what the replanning loop (sim/flight.h) asks of the planner
// that turns the reference into the commanded trajectory every dt: the
// High-level MPCC (eva's and the paper's planner) or the SDDM reference
// governor (the paper's baseline, sddm_governor.h).
//
// The loop calls Solve() every dt with the state reached (position,
// velocity, acceleration, and the progress theta along the reference), reads
// the plan from Horizon() (knots 0 .. N, dt apart, constant jerk between),
// and switches references with SetReference().
#pragma once

#include <Eigen/Core>
#include <vector>

#include "eva/plan/high_level_mpcc.h"
#include "eva/plan/reference_trajectory.h"

namespace eva {

class LocalPlanner {
 public:
  virtual ~LocalPlanner() = default;

  virtual HighLevelMpccSummary Solve(const MpccState& initial) = 0;
  virtual std::vector<MpccKnotSample> Horizon() const = 0;
  // Tracks `reference` (held by reference) from now on. theta_reached_s is
  // the progress reached on the old reference and progress_point_m the point
  // of the old reference there. Returns the progress on the new reference at
  // which the next Solve() should start.
  virtual double SetReference(const ReferenceTrajectory& reference, double theta_reached_s,
                              const Eigen::Vector3d& progress_point_m) = 0;
  // Forgets the previous solution (after the state jumped).
  virtual void ResetWarmStart() = 0;
  // The known map has gained obstacles.
  virtual void MapChanged() {}
};

}  // namespace eva
