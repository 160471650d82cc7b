// The High-level MPCC (paper Sec. III and IV-D): the local trajectory that
// tracks the reference rho(theta), advances along it as fast as it safely
// can, and slows down when flying towards obstacles (EASA).
//
// Model: per axis x, y, z and for the progress theta a triple integrator with
// piecewise-constant jerk (Table I), horizon N steps of dt (default 40 x 0.05
// s = 2 s), every state determined by the initial state and the inputs. eva
// parameterizes the jerks by the equivalent uniform cubic B-spline control
// points (jerk_bspline.h): the same solution space, a banded Jacobian.
// Objective (eq. highf), one Ceres residual block class per term per knot:
//   lambda_1 f_s  tracking   |p_i - rho(theta_i)|^2
//   lambda_2 f_p  progress   (v_theta,i - max rate)^2, a least-squares form of
//                            the paper's reward -dt sum v_theta (mpcc_residuals.h)
//   lambda_3 f_e  EASA       eta(beta) F_c(c(p_i)) (|v_i| - v_thr)^2 (easa.h)
//   lambda_4 f_c  collision  F_c(c(p_i)) at c_thr
//   lambda_5 f_d  limits     cubic penalties on v, a, j and v_theta
// Defaults: the paper and the authors' released simulation configuration
// (tracking 5, EASA 0.1, collision 10, feasibility 100; alpha 3; v_thr 0.1
// m/s; c_thr 0.5 m; EASA distance 2 m; 3 m/s, 6 m/s^2, 8 m/s^3). The progress
// weight is eva's, since its least-squares form has no counterpart in the
// paper. `use_easa = false` drops the EASA blocks and nothing else (the
// ablation).
//
// Solve() warm-starts from the previous solution shifted by one step, its new
// last interval repeating the last jerk (the receding horizon: call it every
// dt with the state reached) or, on the first call and after
// ResetWarmStart(), starts from the reference. The minimizer is
// limited-memory BFGS with a Wolfe line search, as the paper's NLopt
// LD_LBFGS, on z = L^T x, x the free control points and L L^T a fixed banded
// approximation of the Hessian (mpcc_preconditioner.h); options.minimizer
// chooses eva's L-BFGS or Ceres' GradientProblemSolver. A solve that fails
// keeps the best plan it found and says so; the plan never holds NaN. Why
// it is built so, with the measurements: docs/design.md.
//
// Units: positions m, velocities m/s, time and progress theta s (theta is
// the reference's time), in the world frame of the field (ENU, z up).
// Ownership: holds references to the field and the reference, which must
// outlive it. The field may change between solves (sensing updates it in
// place): each Solve() forgets what it remembered of it. Not thread-safe:
// one solver serves one thread (its objective keeps scratch space); solvers
// on the same const field may run in parallel.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "eva/map/esdf_interpolator.h"
#include "eva/plan/local_planner.h"
#include "eva/plan/reference_trajectory.h"

namespace eva {

// How the progress is rewarded: eva's least-squares form, or the released
// code's linear reward (mpcc_residuals.h).
enum class MpccProgressTerm { kTargetRate, kLinearReward };
// How a solve starts from the previous one: eva's shift by one step (the
// receding horizon), or the released code's jerks reused as they are, reset
// to zero jerks (theta: reset_theta_jerk) on a cold start (notes on the
// released code, 1.6).
enum class MpccWarmStart { kShifted, kUnshiftedJerks };
// "target_rate", "linear_reward"; "shifted", "unshifted_jerks" (eva::Error
// for other names).
MpccProgressTerm ParseMpccProgressTerm(const std::string& name);
std::string MpccProgressTermName(MpccProgressTerm term);
MpccWarmStart ParseMpccWarmStart(const std::string& name);
std::string MpccWarmStartName(MpccWarmStart warm_start);
// What minimizes the preconditioned problem: eva's L-BFGS
// (lbfgs_minimizer.h), or Ceres' GradientProblemSolver with LBFGS and a
// Wolfe line search under the same options, the oracle whose rules eva's
// follows. "eva", "ceres".
enum class MpccMinimizer { kEva, kCeres };
MpccMinimizer ParseMpccMinimizer(const std::string& name);
std::string MpccMinimizerName(MpccMinimizer minimizer);

struct HighLevelMpccOptions {
  int horizon = 40;  // N.
  double dt_s = 0.05;
  double tracking_weight = 5.0;       // lambda_1.
  double progress_weight = 1.0;       // lambda_2 (eva's least-squares form).
  double easa_weight = 0.1;           // lambda_3.
  double collision_weight = 10.0;     // lambda_4.
  double feasibility_weight = 100.0;  // lambda_5.
  bool use_easa = true;
  double easa_alpha = 3.0;
  double speed_threshold_mps = 0.1;    // v_thr.
  double easa_distance_m = 2.0;        // EASA's F_c threshold.
  double collision_threshold_m = 0.5;  // c_thr.
  double max_speed_mps = 3.0;
  double max_acceleration_mps2 = 6.0;
  double max_jerk_mps3 = 8.0;
  // v_theta limit, and the progress target of kTargetRate; infinity: no
  // upper limit (the released code has v_theta >= 0 only).
  double max_progress_rate = 2.0;
  bool per_axis_limits = false;   // The paper's per-axis limits instead of magnitudes.
  bool quadratic_limits = false;  // Quadratic hinges (the released code) instead of cubic.
  MpccProgressTerm progress_term = MpccProgressTerm::kTargetRate;
  // Every solve restarts theta at the reference sample nearest to the
  // initial position plus theta_lead_s, with zero rate and acceleration
  // (the released code: 0.4 s), instead of continuing from the state given.
  bool restart_theta_at_nearest_sample = false;
  double theta_lead_s = 0.4;
  // Above 0: theta kept in [theta at the solve's start, reference end +
  // theta_end_margin_s] by a quadratic hinge of this weight (the released
  // code's alpha_5 = 100, margin 1 s).
  double theta_range_weight = 0.0;
  double theta_end_margin_s = 1.0;
  // EASA in the released code's form above this speed and gradient norm
  // (easa.h; 1e-3), with regularized norms at 0. With absolute_distance_gates
  // the EASA and collision terms vanish deeper than their thresholds inside
  // an obstacle (|c| < threshold, as the released code).
  double easa_degenerate_below = 0.0;
  bool absolute_distance_gates = false;
  MpccWarmStart warm_start = MpccWarmStart::kShifted;
  double reset_theta_jerk = 20.0;  // kUnshiftedJerks' cold start (the released code's).
  MpccMinimizer minimizer = MpccMinimizer::kEva;
  int max_iterations = 200;
  // Objective evaluations, line searches included (0: no limit); the
  // released code's NLopt maxeval is 200. Ceres' solver has no such limit
  // (kCeres needs 0).
  int max_evaluations = 0;
  double max_time_s = 0.1;
  double function_tolerance = 1e-4;  // Relative, as the original planner's ftol_rel.
  // A warm-started plan that barely moves (starting slower than this and
  // covering less than this speed times the horizon, with the reference going
  // on farther) is solved again from a cold start and the cheaper plan kept
  // (docs/design.md, "The stall restart"). 0: never.
  double stall_speed_mps = 0.3;
  // A warm-started plan with a knot inside an obstacle of the field (a
  // negative distance) is solved again from a cold start, which follows the
  // reference, and the plan that stays farther from the obstacles kept:
  // eva's correction of the soft collision term (docs/design.md, "The
  // obstacle restart").
  bool restart_when_plan_enters_obstacle = true;

  bool IsValid(std::string* error) const;
};

namespace internal {
class MpccObjective;
class MpccPreconditioner;
}  // namespace internal

class HighLevelMpcc {
 public:
  // Holds references: the field and the reference must outlive the solver.
  // Throws eva::Error for invalid options.
  HighLevelMpcc(const EsdfInterpolator& esdf, const ReferenceTrajectory& reference,
                const HighLevelMpccOptions& options);
  ~HighLevelMpcc();
  HighLevelMpcc(const HighLevelMpcc&) = delete;
  HighLevelMpcc& operator=(const HighLevelMpcc&) = delete;

  // Costs are named tracking, progress, easa, collision and feasibility.
  LocalPlanSummary Solve(const MpccState& initial);
  // The plan's knots 0 .. N (empty before the first solve).
  std::vector<MpccKnotSample> Horizon() const;
  // The full state at knot i of the plan (knot 1: where the vehicle is after dt).
  MpccState StateAtKnot(int i) const;
  // The plan's jerk inputs u_0 .. u_{N-1} (x, y, z, theta), the paper's
  // decision variables.
  std::vector<Eigen::Vector4d> Jerks() const;
  // Forget the previous solution (the next solve starts from the reference).
  void ResetWarmStart() { control_points_.clear(); }
  // Tracks `reference` from now on (held by reference, as in the
  // constructor). The previous solution stays the warm start, its progress
  // shifted by -theta_shift_s: theta_shift_s on the old reference is where
  // the new one starts (the replanning loop starts each reference at the
  // vehicle, so the shift is the progress reached on the old one).
  void SetReference(const ReferenceTrajectory& reference, double theta_shift_s);

 private:
  void ColdStart(const MpccState& initial);
  // The LBFGS solve from the current control points (the guess).
  LocalPlanSummary Minimize(const MpccState& initial);
  // The control points of `jerks` (x, y, z, theta per interval) from the
  // initial state.
  void SetControlPointsFromJerks(const MpccState& initial,
                                 const std::vector<Eigen::Vector4d>& jerks);
  bool Stalled(const MpccState& initial) const;
  // The least field distance over the plan's knots 1 .. N.
  double MinKnotDistance() const;

  const EsdfInterpolator* esdf_;
  const ReferenceTrajectory* reference_;
  HighLevelMpccOptions options_;
  std::unique_ptr<internal::MpccObjective> objective_;  // The residual blocks.
  std::unique_ptr<internal::MpccPreconditioner> preconditioner_;
  std::vector<Eigen::Vector4d> control_points_;  // c_{-1} .. c_{N+1}, (x, y, z, theta).
};

}  // namespace eva
