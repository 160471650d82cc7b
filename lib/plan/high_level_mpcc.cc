#include "eva/plan/high_level_mpcc.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

#include "easa.h"
#include "eva/common/enum_names.h"
#include "eva/common/error.h"
#include "eva/plan/jerk_bspline.h"
#include "eva/solve/lbfgs_minimizer.h"
#include "mpcc_objective.h"
#include "mpcc_preconditioner.h"

namespace eva {
namespace {

// The free control points c_2 .. c_{N+1} are stored from index 3 on (c_{-1}
// first).
constexpr int kFirstFree = 3;
static_assert(sizeof(Eigen::Vector4d) == 4 * sizeof(double));

KnotState Channel(const MpccState& s, int c) {
  if (c < 3) return {s.position_m[c], s.velocity_mps[c], s.acceleration_mps2[c]};
  return {s.theta_s, s.theta_rate, s.theta_acceleration};
}

}  // namespace

namespace {
constexpr EnumName<MpccProgressTerm> kProgressTermNames[] = {
    {MpccProgressTerm::kTargetRate, "target_rate"},
    {MpccProgressTerm::kLinearReward, "linear_reward"}};
constexpr EnumName<MpccWarmStart> kWarmStartNames[] = {
    {MpccWarmStart::kShifted, "shifted"}, {MpccWarmStart::kUnshiftedJerks, "unshifted_jerks"}};
constexpr EnumName<MpccMinimizer> kMinimizerNames[] = {{MpccMinimizer::kEva, "eva"},
                                                       {MpccMinimizer::kCeres, "ceres"}};
}  // namespace

MpccProgressTerm ParseMpccProgressTerm(const std::string& name) {
  return ParseEnum(kProgressTermNames, name, "progress term");
}
std::string MpccProgressTermName(MpccProgressTerm term) { return NameOf(kProgressTermNames, term); }
MpccWarmStart ParseMpccWarmStart(const std::string& name) {
  return ParseEnum(kWarmStartNames, name, "warm start");
}
std::string MpccWarmStartName(MpccWarmStart warm_start) {
  return NameOf(kWarmStartNames, warm_start);
}
MpccMinimizer ParseMpccMinimizer(const std::string& name) {
  return ParseEnum(kMinimizerNames, name, "minimizer");
}
std::string MpccMinimizerName(MpccMinimizer minimizer) {
  return NameOf(kMinimizerNames, minimizer);
}

bool HighLevelMpccOptions::IsValid(std::string* error) const {
  std::string e;
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (horizon < 2)
    e = "horizon must be at least 2 steps";
  else if (!positive(dt_s))
    e = "dt must be positive";
  else if (!non_negative(tracking_weight) || !non_negative(progress_weight) ||
           !non_negative(easa_weight) || !non_negative(collision_weight) ||
           !non_negative(feasibility_weight) || !non_negative(theta_range_weight))
    e = "weights must be zero or positive";
  else if (!positive(max_speed_mps) || !positive(max_acceleration_mps2) ||
           !positive(max_jerk_mps3) || !(max_progress_rate > 0.0))
    e = "limits must be positive";
  else if (minimizer == MpccMinimizer::kCeres && max_evaluations != 0)
    e = "minimizer ceres has no evaluation limit: max_evaluations must be 0";
  else if (progress_term == MpccProgressTerm::kTargetRate && !std::isfinite(max_progress_rate))
    e = "max_progress_rate is the progress target and must be finite";
  else if (!std::isfinite(easa_alpha) || !std::isfinite(speed_threshold_mps) ||
           !std::isfinite(easa_distance_m) || !std::isfinite(collision_threshold_m))
    e = "EASA and collision parameters must be finite";
  else if (!non_negative(easa_degenerate_below) || !non_negative(theta_lead_s) ||
           !non_negative(theta_end_margin_s) || !std::isfinite(reset_theta_jerk))
    e = "theta_lead_s, theta_end_margin_s and easa_degenerate_below must be zero or positive";
  else if (max_iterations <= 0 || max_evaluations < 0 || !positive(max_time_s))
    e = "iterations and time limit must be positive";
  else if (!non_negative(stall_speed_mps))
    e = "stall_speed_mps must be zero or positive";
  if (e.empty()) return true;
  if (error != nullptr) *error = "High-level MPCC: " + e;
  return false;
}

namespace {

const HighLevelMpccOptions& Validated(const HighLevelMpccOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(error);
  return options;
}

// |d rho / d theta| on average (m per reference second).
double MeanSpeed(const ReferenceTrajectory& reference) {
  return reference.duration_s() > 0.0 ? reference.LengthM() / reference.duration_s() : 0.0;
}

}  // namespace

HighLevelMpcc::HighLevelMpcc(const EsdfInterpolator& esdf, const ReferenceTrajectory& reference,
                             const HighLevelMpccOptions& options)
    : esdf_(&esdf),
      reference_(&reference),
      options_(Validated(options)),
      objective_(std::make_unique<internal::MpccObjective>(&esdf, &reference, options)),
      preconditioner_(
          std::make_unique<internal::MpccPreconditioner>(options, MeanSpeed(reference))) {}

HighLevelMpcc::~HighLevelMpcc() = default;

void HighLevelMpcc::SetReference(const ReferenceTrajectory& reference, double theta_shift_s) {
  reference_ = &reference;
  objective_ = std::make_unique<internal::MpccObjective>(esdf_, &reference, options_);
  preconditioner_ = std::make_unique<internal::MpccPreconditioner>(options_, MeanSpeed(reference));
  for (auto& cp : control_points_) cp[3] -= theta_shift_s;
}

void HighLevelMpcc::ColdStart(const MpccState& initial) {
  // theta: from the initial progress state, a constant jerk that brings the
  // progress rate to half its limit by the end of the horizon (or zero jerk
  // when it is already there); x, y, z: the reference at those progress
  // values. A guess that moves matters from rest: started still (zero jerk),
  // the first line searches can take steps so small that the relative
  // function tolerance ends the solve with the vehicle still at rest, and the
  // warm starts after it keep it there (the hover freeze the original planner
  // also had; it reset theta's jerk to a positive value for that reason).
  const int n = options_.horizon;
  const double dt = options_.dt_s;
  const double horizon_s = n * dt;
  const double target_rate = 0.5 * options_.max_progress_rate;
  const double theta_jerk =
      initial.theta_rate < target_rate
          ? 2.0 * (target_rate - initial.theta_rate - initial.theta_acceleration * horizon_s) /
                (horizon_s * horizon_s)
          : 0.0;
  control_points_.assign(n + 3, Eigen::Vector4d::Zero());
  for (int c = 0; c < 4; ++c) {
    const auto init = InitialControlPoints(Channel(initial, c), dt);
    for (int k = 0; k < 3; ++k) control_points_[k][c] = init[k];
  }
  for (int k = 3; k < n + 3; ++k) {
    auto& cp = control_points_[k];
    cp[3] = NextControlPoint(control_points_[k - 3][3], control_points_[k - 2][3],
                             control_points_[k - 1][3], theta_jerk, dt);
    cp.head<3>() = reference_->Position(cp[3]);
  }
}

void HighLevelMpcc::SetControlPointsFromJerks(const MpccState& initial,
                                              const std::vector<Eigen::Vector4d>& jerks) {
  const int n = options_.horizon;
  const double dt = options_.dt_s;
  control_points_.assign(n + 3, Eigen::Vector4d::Zero());
  for (int c = 0; c < 4; ++c) {
    const auto init = InitialControlPoints(Channel(initial, c), dt);
    for (int k = 0; k < 3; ++k) control_points_[k][c] = init[k];
    for (int k = 3; k < n + 3; ++k) {
      control_points_[k][c] = NextControlPoint(control_points_[k - 3][c], control_points_[k - 2][c],
                                               control_points_[k - 1][c], jerks[k - 3][c], dt);
    }
  }
}

LocalPlanSummary HighLevelMpcc::Solve(const MpccState& given) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = options_.horizon;
  MpccState initial = given;
  if (options_.restart_theta_at_nearest_sample) {
    // The released code's carrot: theta restarts every solve at the nearest
    // reference sample plus a lead, with zero rate and acceleration.
    const auto& knots = reference_->knots();
    size_t nearest = 0;
    for (size_t k = 1; k < knots.size(); ++k) {
      if ((knots[k] - initial.position_m).squaredNorm() <
          (knots[nearest] - initial.position_m).squaredNorm()) {
        nearest = k;
      }
    }
    initial.theta_s = reference_->dt_s() * static_cast<double>(nearest) + options_.theta_lead_s;
    initial.theta_rate = initial.theta_acceleration = 0.0;
  }
  objective_->SetProgressRange(initial.theta_s,
                               reference_->duration_s() + options_.theta_end_margin_s);
  const bool warm = static_cast<int>(control_points_.size()) == n + 3;
  if (options_.warm_start == MpccWarmStart::kUnshiftedJerks) {
    // The previous jerks as they are, from the new initial state; reset
    // values on a cold start.
    const std::vector<Eigen::Vector4d> jerks =
        warm ? Jerks()
             : std::vector<Eigen::Vector4d>(n, Eigen::Vector4d(0, 0, 0, options_.reset_theta_jerk));
    SetControlPointsFromJerks(initial, jerks);
  } else if (warm) {
    // Shift the previous control points by one step, the new last interval
    // repeating the last jerk.
    const std::vector<Eigen::Vector4d> previous = control_points_;
    for (int k = 0; k + 1 < n + 3; ++k) control_points_[k] = previous[k + 1];
    control_points_[n + 2] =
        4.0 * previous[n + 2] - 6.0 * previous[n + 1] + 4.0 * previous[n] - previous[n - 1];
  } else {
    ColdStart(initial);
  }
  LocalPlanSummary summary = Minimize(initial);
  summary.warm_started = warm;
  // A warm start can settle in a stall, or across an obstacle after the
  // reference changed, that a fresh start from the reference escapes: solve
  // again from there and keep the cheaper plan, or the one farther from the
  // obstacles.
  const bool stalled = warm && Stalled(initial);
  const double warm_clearance =
      warm && options_.restart_when_plan_enters_obstacle ? MinKnotDistance() : 0.0;
  const bool blocked = warm && options_.restart_when_plan_enters_obstacle && warm_clearance < 0.0;
  if (stalled || blocked) {
    const std::vector<Eigen::Vector4d> warm_solution = control_points_;
    ColdStart(initial);
    LocalPlanSummary cold = Minimize(initial);
    cold.warm_started = false;
    cold.cold_restart = true;
    cold.iterations += summary.iterations;
    cold.evaluations += summary.evaluations;
    const bool take_cold =
        blocked ? MinKnotDistance() > warm_clearance : cold.final_cost < summary.final_cost;
    if (take_cold) {
      summary = cold;
    } else {
      control_points_ = warm_solution;
      summary.cold_restart = true;
      summary.iterations = cold.iterations;
      summary.evaluations = cold.evaluations;
    }
  }
  summary.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

double HighLevelMpcc::MinKnotDistance() const {
  double least = HUGE_VAL;
  for (int i = 1; i <= options_.horizon; ++i) {
    least = std::min(least, esdf_->Distance(StateAtKnot(i).position_m));
  }
  return least;
}

bool HighLevelMpcc::Stalled(const MpccState& initial) const {
  const double threshold = options_.stall_speed_mps;
  if (!(threshold > 0.0) || initial.velocity_mps.norm() >= threshold) return false;
  const double horizon_s = options_.horizon * options_.dt_s;
  const MpccState end = StateAtKnot(options_.horizon);
  const bool barely_moves = (end.position_m - initial.position_m).norm() < threshold * horizon_s;
  // Somewhere to go: the reference goes on well beyond the plan's end.
  const Eigen::Vector3d ahead = reference_->Position(reference_->duration_s());
  return barely_moves && (ahead - end.position_m).norm() > threshold * horizon_s;
}

LocalPlanSummary HighLevelMpcc::Minimize(const MpccState& initial) {
  LocalPlanSummary summary;
  const int n = options_.horizon;
  const double dt = options_.dt_s;
  for (int c = 0; c < 4; ++c) {
    const auto init = InitialControlPoints(Channel(initial, c), dt);
    for (int k = 0; k < 3; ++k) control_points_[k][c] = init[k];
  }
  const std::vector<Eigen::Vector4d> start_guess = control_points_;

  // Limited-memory BFGS on z = L^T x, x the free control points c_2 ..
  // c_{N+1} and L L^T a fixed approximation of the Hessian
  // (mpcc_preconditioner.h). The residual blocks give the gradient in x; L^-1
  // maps it to z.
  struct ScaledObjective : public ceres::FirstOrderFunction {
    const internal::MpccObjective* objective;
    const internal::MpccPreconditioner* preconditioner;
    std::vector<Eigen::Vector4d>* points;
    int n;
    mutable std::vector<Eigen::Vector4d> g;  // Scratch.
    // The last point evaluated and its terms: usually the solution, whose
    // terms the summary then needs not evaluate again.
    mutable std::vector<double> last_z;
    mutable std::array<double, internal::kNumTerms> last_terms;
    // The control points at z (the first three are the initial state's).
    // (A vector of Vector4d is 4 n contiguous doubles: solved in place.)
    void SetControlPoints(const double* z) const {
      double* x = (*points)[kFirstFree].data();
      std::copy(z, z + 4 * n, x);
      preconditioner->SolveTransposed(x);
    }
    bool Evaluate(const double* z, double* cost, double* gradient) const override {
      SetControlPoints(z);
      last_z.clear();
      double* terms = last_terms.data();
      if (!objective->Evaluate(*points, gradient != nullptr ? &g : nullptr, terms)) return false;
      last_z.assign(z, z + 4 * n);
      // The paper's cost itself: P models its Hessian, so that in z the
      // Hessian is close to the identity and the unit step close to Newton's.
      *cost = 0.0;
      for (double t : last_terms) *cost += t;
      if (gradient != nullptr) {
        std::copy(g[kFirstFree].data(), g[kFirstFree].data() + 4 * n, gradient);
        preconditioner->Solve(gradient);
      }
      return true;
    }
    int NumParameters() const override { return 4 * n; }
  };
  ScaledObjective scaled;
  scaled.objective = objective_.get();
  scaled.preconditioner = preconditioner_.get();
  scaled.points = &control_points_;
  scaled.n = n;
  std::vector<double> z(4 * n);
  for (int k = 0; k < n; ++k) {
    Eigen::Map<Eigen::Vector4d> zk(&z[4 * k]);
    zk = control_points_[kFirstFree + k];
  }
  preconditioner_->MultiplyTransposed(z.data());
  internal::LbfgsOptions solver;
  solver.max_iterations = options_.max_iterations;
  solver.max_evaluations = options_.max_evaluations;
  solver.max_time_s = options_.max_time_s;
  solver.function_tolerance = options_.function_tolerance;
  const internal::LbfgsSummary result = options_.minimizer == MpccMinimizer::kEva
                                            ? internal::MinimizeLbfgs(scaled, solver, z.data())
                                            : internal::MinimizeWithCeres(scaled, solver, z.data());
  scaled.SetControlPoints(z.data());

  bool finite = true;
  for (const auto& cp : control_points_) finite = finite && cp.allFinite();
  std::array<double, internal::kNumTerms> terms = scaled.last_terms;
  bool have_terms = scaled.last_z == z;
  summary.message = result.message;
  switch (result.termination) {
    case internal::LbfgsTermination::kConverged:
      summary.status = LocalPlanStatus::kConverged;
      break;
    case internal::LbfgsTermination::kNoConvergence:
      summary.status = LocalPlanStatus::kIterationLimit;
      break;
    case internal::LbfgsTermination::kLineSearchFailed:
      summary.status = LocalPlanStatus::kNoDescent;
      break;
    case internal::LbfgsTermination::kFailure:
      summary.status = LocalPlanStatus::kFailure;
      break;
  }
  if (!finite || summary.status == LocalPlanStatus::kFailure) {
    control_points_ = start_guess;  // The best plan there is: the guess.
    summary.status = LocalPlanStatus::kFailure;
    summary.message = "kept the initial guess (" + result.message + ")";
    have_terms = false;
  }
  if (!have_terms) objective_->Evaluate(control_points_, nullptr, terms.data());
  summary.iterations = result.iterations;
  summary.evaluations = result.evaluations;
  summary.initial_cost = result.initial_cost;
  summary.final_cost = 0.0;
  for (int t = 0; t < internal::kNumTerms; ++t) {
    summary.costs.push_back({internal::MpccTermName(static_cast<internal::MpccTerm>(t)), terms[t]});
    summary.final_cost += terms[t];
  }
  return summary;
}

std::vector<Eigen::Vector4d> HighLevelMpcc::Jerks() const {
  std::vector<Eigen::Vector4d> u;
  if (control_points_.empty()) return u;
  for (int i = 0; i < options_.horizon; ++i) {
    Eigen::Vector4d j;
    for (int c = 0; c < 4; ++c) {
      j[c] = JerkFromControlPoints(control_points_[i][c], control_points_[i + 1][c],
                                   control_points_[i + 2][c], control_points_[i + 3][c],
                                   options_.dt_s);
    }
    u.push_back(j);
  }
  return u;
}

MpccState HighLevelMpcc::StateAtKnot(int i) const {
  MpccState s;
  if (control_points_.empty() || i < 0 || i > options_.horizon) return s;
  for (int c = 0; c < 4; ++c) {
    const KnotState k = KnotFromControlPoints(control_points_[i][c], control_points_[i + 1][c],
                                              control_points_[i + 2][c], options_.dt_s);
    if (c < 3) {
      s.position_m[c] = k.p;
      s.velocity_mps[c] = k.v;
      s.acceleration_mps2[c] = k.a;
    } else {
      s.theta_s = k.p;
      s.theta_rate = k.v;
      s.theta_acceleration = k.a;
    }
  }
  return s;
}

std::vector<MpccKnotSample> HighLevelMpcc::Horizon() const {
  std::vector<MpccKnotSample> knots;
  if (control_points_.empty()) return knots;
  const int n = options_.horizon;
  const double dt = options_.dt_s;
  const internal::EasaParameters easa = internal::EasaParametersOf(options_);
  for (int i = 0; i <= n; ++i) {
    MpccKnotSample k;
    k.t_s = i * dt;
    const int interval = std::min(i, n - 1);  // The jerk of [t_i, t_i+1).
    Eigen::Vector4d p, v, a, j;
    for (int c = 0; c < 4; ++c) {
      const KnotState s = KnotFromControlPoints(control_points_[i][c], control_points_[i + 1][c],
                                                control_points_[i + 2][c], dt);
      p[c] = s.p;
      v[c] = s.v;
      a[c] = s.a;
      j[c] = JerkFromControlPoints(control_points_[interval][c], control_points_[interval + 1][c],
                                   control_points_[interval + 2][c],
                                   control_points_[interval + 3][c], dt);
    }
    k.position_m = p.head<3>();
    k.velocity_mps = v.head<3>();
    k.acceleration_mps2 = a.head<3>();
    k.jerk_mps3 = j.head<3>();
    k.theta_s = p[3];
    k.theta_rate = v[3];
    k.theta_acceleration = a[3];
    knots.push_back(k);
  }
  // The field at every knot in one batch (Evaluate's samples, to the bit).
  std::vector<Eigen::Vector3d> positions_m(knots.size());
  for (size_t i = 0; i < knots.size(); ++i) positions_m[i] = knots[i].position_m;
  std::vector<DistanceSample> fields(knots.size());
  esdf_->EvaluateMany(positions_m.data(), static_cast<int>(knots.size()), HUGE_VAL, fields.data());
  for (size_t i = 0; i < knots.size(); ++i) {
    knots[i].distance_m = fields[i].distance_m;
    knots[i].eta = internal::EvaluateEasa(fields[i], knots[i].velocity_mps, easa).eta;
  }
  return knots;
}

}  // namespace eva
