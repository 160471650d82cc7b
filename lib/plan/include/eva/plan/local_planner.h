// LocalPlanner: what the replanning loop (sim/flight.h) asks of the planner
// that turns the reference into the commanded trajectory every dt: the
// High-level MPCC (eva's and the paper's planner) or the SDDM reference
// governor (the paper's baseline, sddm_governor.h), or any other registered
// in sim/planner_registry.h.
//
// The loop calls Solve() every dt with the state reached (position,
// velocity, acceleration, and the progress theta along the reference), reads
// the plan from Horizon() (knots 0 .. N, dt apart, constant jerk between),
// and switches references with SetReference(). Solve() reports what happened
// in a LocalPlanSummary, the same for every planner: its status says whether
// the plan is usable, its costs are the planner's own terms by name.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "eva/plan/reference_trajectory.h"

namespace eva {

// The state at the start of a plan: the vehicle's (or the previous plan's)
// position, velocity and acceleration, and the progress along the reference.
struct MpccState {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration_mps2 = Eigen::Vector3d::Zero();
  double theta_s = 0.0;     // Progress along the reference (reference seconds).
  double theta_rate = 0.0;  // d theta / dt.
  double theta_acceleration = 0.0;
};

// One knot of a plan.
struct MpccKnotSample {
  double t_s = 0.0;
  Eigen::Vector3d position_m, velocity_mps, acceleration_mps2;
  Eigen::Vector3d jerk_mps3;  // On [t, t + dt) (the last knot repeats the last interval's).
  double theta_s = 0.0, theta_rate = 0.0, theta_acceleration = 0.0;
  double eta = 1.0;         // EASA risk weight at the knot.
  double distance_m = 0.0;  // ESDF at the knot.
};

enum class LocalPlanStatus {
  kConverged,       // The planner's stopping test was met.
  kIterationLimit,  // Its iteration, evaluation or time limit stopped it: usable.
  kNoDescent,       // It could not improve the plan further: usable.
  kFailure,         // No usable plan was found; the one kept is the start guess.
};

// "converged", "iteration_limit", "no_descent", "failure".
std::string LocalPlanStatusName(LocalPlanStatus status);

struct TermCost {
  std::string name;
  double cost = 0.0;
};

struct LocalPlanSummary {
  LocalPlanStatus status = LocalPlanStatus::kFailure;
  std::string message;  // The planner's reason, one phrase.
  int iterations = 0;
  int evaluations = 0;  // Of the objective (each with its gradient), line searches included.
  double initial_cost = 0.0, final_cost = 0.0;
  std::vector<TermCost> costs;  // Per term at the solution, in the planner's units.
  bool warm_started = false;
  bool cold_restart = false;  // A stalled warm start was solved again (the MPCC's stall_speed_mps).
  double solve_ms = 0.0;

  bool usable() const { return status != LocalPlanStatus::kFailure; }
  // The cost of the term `name` (0 when the planner has none of that name).
  double Cost(const std::string& name) const;
  std::string BriefReport() const;
};

class LocalPlanner {
 public:
  virtual ~LocalPlanner() = default;

  virtual LocalPlanSummary Solve(const MpccState& initial) = 0;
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
