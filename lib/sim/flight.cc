#include "eva/sim/flight.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>

#include "eva/common/enum_names.h"
#include "eva/common/error.h"
#include "eva/common/statistics.h"
#include "eva/map/esdf_interpolator.h"
#include "eva/path/astar.h"
#include "eva/sim/ideal_vehicle.h"
#include "eva/sim/map_window.h"
#include "eva/sim/planner_registry.h"
#include "eva/sim/trajectory_metrics.h"

namespace eva {

namespace {
constexpr EnumName<VehicleKind> kVehicleNames[] = {{VehicleKind::kIdeal, "ideal"},
                                                   {VehicleKind::kQuadrotor, "quadrotor"}};
constexpr EnumName<FlightOutcome> kOutcomeNames[] = {{FlightOutcome::kGoal, "goal"},
                                                     {FlightOutcome::kCollision, "collision"},
                                                     {FlightOutcome::kStuck, "stuck"},
                                                     {FlightOutcome::kTimeout, "timeout"},
                                                     {FlightOutcome::kFailure, "failure"}};
}  // namespace

VehicleKind ParseVehicleKind(const std::string& name) {
  return ParseEnum(kVehicleNames, name, "vehicle");
}

std::string VehicleKindName(VehicleKind kind) { return NameOf(kVehicleNames, kind); }

std::string FlightOutcomeName(FlightOutcome outcome) { return NameOf(kOutcomeNames, outcome); }

FlightMission FlightMission::ToGoal(const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m) {
  FlightMission m;
  m.start_m = start_m;
  m.goal_m = goal_m;
  return m;
}

FlightMission FlightMission::AlongRoute(const Route& route) {
  FlightMission m;
  m.start_m = route.front();
  m.goal_m = route.back();
  m.route = route;
  return m;
}

ReferencePlannerOptions FlightOptions::DefaultReferenceOptions() {
  ReferencePlannerOptions o;
  o.local_range_m = 10.0;
  o.astar.heuristic_weight = 2.0;
  o.max_clearance_retries = 1;
  o.mpc.max_time_s = 10.0;
  o.astar.max_time_s = 60.0;
  return o;
}

HighLevelMpccOptions FlightOptions::DefaultMpccOptions() {
  HighLevelMpccOptions o;
  o.max_time_s = 5.0;
  return o;
}

bool FlightOptions::IsValid(std::string* error) const {
  std::string e;
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  const double ratio = mpcc.dt_s / control_period_s;
  if (!reference.IsValid(&e) || !mpcc.IsValid(&e) || !sensing.IsValid(&e) ||
      (vehicle == VehicleKind::kQuadrotor && !quadrotor.IsValid(&e)) || !sddm.IsValid(&e)) {
    // e is set.
  } else if (!positive(control_period_s) || std::abs(ratio - std::round(ratio)) > 1e-9 ||
             std::round(ratio) < 1) {
    e = "flight: the MPCC step must be a whole number of control periods";
  } else if (!positive(reference_period_s) || !positive(max_flight_time_s) ||
             !positive(stuck_time_s) || !positive(progress_period_s) ||
             !non_negative(plan_replan_interval_s)) {
    e = "flight: periods and time limits must be positive";
  } else if (!non_negative(body_radius_m) || !positive(goal_tolerance_m) ||
             !(goal_max_speed_mps > 0.0) || !non_negative(stuck_progress_m) ||
             !positive(plan_reset_error_m) || !non_negative(start_search_radius_m)) {
    e = "flight: radii, tolerances and thresholds must be positive";
  } else if (max_reference_failures < 1) {
    e = "flight: max_reference_failures must be at least 1";
  } else if (max_dense_voxels < 0 || !positive(window_shift_m) || !positive(window_height_m) ||
             !(window_m >= 2.0 * (window_shift_m + sensing.esdf_update_radius_m +
                                  reference.local_range_m) &&
               std::isfinite(window_m))) {
    e = "flight: the window must be at least twice its shift, the ESDF update radius and the "
        "reference's local range (window_m " +
        std::to_string(window_m) + " m)";
  }
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

GridSpec FlightWindow(const GridSpec& map, const Eigen::Vector3d& position_m,
                      const FlightOptions& options) {
  if (map.NumVoxels() <= options.max_dense_voxels) return map;
  const double res = map.resolution_m;
  const Eigen::Vector3i size(static_cast<int>(std::ceil(options.window_m / res)),
                             static_cast<int>(std::ceil(options.window_m / res)),
                             static_cast<int>(std::ceil(options.window_height_m / res)));
  GridSpec window = map;
  window.dims = size.cwiseMin(map.dims);
  const Eigen::Vector3i corner =
      (map.VoxelOf(position_m) - window.dims / 2).cwiseMax(0).cwiseMin(map.dims - window.dims);
  return window.Shifted(corner);
}

double FlightBytesPerVoxel() {
  // Known map and field, true map and field (1 + 4 each), A*'s tag and node
  // (4 + 16), a transform's buffer (4), the local map, field and seen flags
  // (1 + 4 + 1).
  return 40.0;
}

namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// The plan's state at tau seconds after its start: constant jerk between knots.
VehicleCommand SamplePlan(const std::vector<MpccKnotSample>& knots, double dt, double tau) {
  const int last = static_cast<int>(knots.size()) - 1;
  int i = static_cast<int>(std::floor(tau / dt + 1e-9));
  i = std::max(0, std::min(i, last - 1));
  const MpccKnotSample& k = knots[i];
  const double h = std::min(tau - i * dt, (last - i) * dt);
  VehicleCommand c;
  c.jerk_mps3 = k.jerk_mps3;
  c.position_m = k.position_m + k.velocity_mps * h + k.acceleration_mps2 * (h * h / 2.0) +
                 k.jerk_mps3 * (h * h * h / 6.0);
  c.velocity_mps = k.velocity_mps + k.acceleration_mps2 * h + k.jerk_mps3 * (h * h / 2.0);
  c.acceleration_mps2 = k.acceleration_mps2 + k.jerk_mps3 * h;
  if (tau >= last * dt) {  // Past the horizon: hold the last knot.
    c.position_m = knots[last].position_m;
    c.velocity_mps.setZero();
    c.acceleration_mps2.setZero();
    c.jerk_mps3.setZero();
  }
  return c;
}

// True when a knot of the reference from theta on lies in an occupied voxel.
bool ReferenceCollides(const ReferenceTrajectory& reference, double theta_s,
                       const OccupancyGrid& known) {
  const GridSpec& spec = known.spec();
  const auto& knots = reference.knots();
  const int first = std::max(0, static_cast<int>(std::floor(theta_s / reference.dt_s())));
  for (size_t i = static_cast<size_t>(first); i < knots.size(); ++i) {
    const Eigen::Vector3i v = spec.VoxelOf(knots[i]);
    if (spec.Contains(v) && known.IsOccupied(v)) return true;
  }
  return false;
}

// The state of one flight; Run() is the loop described in flight.h.
class FlightSimulation {
 public:
  // `world`: the true map; `true_esdf`: its field when the window is the
  // whole map (which must outlive the simulation), else null: the field of
  // the window is kept.
  FlightSimulation(std::shared_ptr<const SparseOccupancy> world, const Esdf* true_esdf,
                   const GridSpec& window, const FlightMission& mission,
                   const FlightOptions& options, const PlannerEntry& planner)
      : options_(options),
        planner_entry_(planner),
        world_(world),
        windowed_(true_esdf == nullptr),
        goal_(mission.goal_m),
        route_(mission.route),
        truth_window_(windowed_ ? std::make_unique<TrueFieldWindow>(
                                      world, window, options.sensing.esdf_update_radius_m)
                                : nullptr),
        truth_(windowed_ ? truth_window_->field() : *true_esdf),
        sensor_(world, window, options.sensing),
        known_field_(sensor_.known_esdf(), options.reference.interpolation),
        local_field_(sensor_.local_esdf(), options.reference.interpolation),
        planner_(sensor_.known_esdf(), options.reference),
        period_(options.control_period_s),
        dt_(options.mpcc.dt_s) {
    if (options.vehicle == VehicleKind::kIdeal) {
      vehicle_ = std::make_unique<IdealVehicle>();
    } else {
      vehicle_ = std::make_unique<QuadrotorVehicle>(options.quadrotor);
    }
    VehicleState initial;
    initial.position_m = mission.start_m;
    // Facing the goal, or the route a metre ahead.
    const Eigen::Vector3d ahead = (route_ ? route_->At(1.0) : mission.goal_m) - mission.start_m;
    yaw_ = std::atan2(ahead.y(), ahead.x());
    initial.orientation = OrientationFromYaw(yaw_);
    vehicle_->Reset(initial);
    best_distance_ = DistanceToGo();
  }

  FlightLog Run();

 private:
  // Windowed: moves the window when the vehicle is window_shift_m from its
  // centre, with the true map's field and the sensor's maps.
  void FollowVehicle();
  // The goal of the reference's A*: the goal, or where the straight line to
  // it leaves the window's inside (the nearest traversable voxel there).
  Eigen::Vector3d SearchGoal(const Eigen::Vector3d& from) const;
  void PlanReference(const std::string& reason);
  void SolvePlan(const MpccState& initial);
  MpccState PlanFeedState() const;
  // A knot of the plan's first half inside a known (inflated) obstacle (not
  // unseen space, which the local field may count as occupied).
  bool PlanEntersObstacle() const {
    for (size_t k = 0; k <= plan_.size() / 2 && k < plan_.size(); ++k) {
      if (known_field_.Distance(plan_[k].position_m) < 0.0) return true;
    }
    return false;
  }
  void Record();
  void CheckEnd();
  void End(FlightOutcome outcome, const std::string& message) {
    log_.summary.outcome = outcome;
    log_.summary.message = message;
    ended_ = true;
  }
  double Now() const { return static_cast<double>(tick_) * period_; }
  // Along a route: the progress reached is the route point nearest to the
  // vehicle between where the current reference joined the route and the
  // route's arc length at the local planner's progress theta_s on it.
  void UpdateRouteProgress(double theta_s) {
    if (reference_arcs_.empty()) return;
    const double u = std::clamp(theta_s / reference_->dt_s(), 0.0,
                                static_cast<double>(reference_arcs_.size() - 1));
    const size_t i = std::min(static_cast<size_t>(u), reference_arcs_.size() - 1);
    const size_t j = std::min(i + 1, reference_arcs_.size() - 1);
    const double planner_arc = reference_arcs_[i] + (u - static_cast<double>(i)) *
                                                        (reference_arcs_[j] - reference_arcs_[i]);
    route_progress_m_ =
        route_->Project(vehicle_->state().position_m, reference_arcs_.front(), planner_arc);
  }
  // To the goal, or along the route from the progress reached, plus the
  // vehicle's distance to the route there.
  double DistanceToGo() const {
    const Eigen::Vector3d& p = vehicle_->state().position_m;
    if (!route_) return (p - goal_).norm();
    return route_->length_m() - route_progress_m_ + (p - route_->At(route_progress_m_)).norm();
  }

  const FlightOptions& options_;
  const PlannerEntry& planner_entry_;
  const std::shared_ptr<const SparseOccupancy> world_;
  const bool windowed_;
  const Eigen::Vector3d goal_;
  const std::optional<Route> route_;
  double route_progress_m_ = 0.0;       // Arc length reached along route_.
  std::vector<double> reference_arcs_;  // Route arc length at each knot of reference_.
  // Windowed: the true map's field in the window (map_window.h).
  const std::unique_ptr<TrueFieldWindow> truth_window_;
  const EsdfInterpolator truth_;
  Sensor sensor_;
  const EsdfInterpolator known_field_;
  const EsdfInterpolator local_field_;  // The local planner's (sensing.h).
  ReferencePlanner planner_;
  const double period_, dt_;
  std::unique_ptr<Vehicle> vehicle_;
  double yaw_ = 0.0;

  std::unique_ptr<ReferenceTrajectory> reference_;  // The one the MPCC tracks.
  std::unique_ptr<LocalPlanner> local_;
  std::vector<MpccKnotSample> plan_;  // The latest plan.
  double plan_t_ = 0.0;
  int64_t tick_ = 0;
  int64_t next_reference_tick_ = 0, next_mpcc_tick_ = 0;
  int consecutive_failures_ = 0;
  bool map_changed_ = false;
  double best_distance_ = 0.0, best_distance_t_ = 0.0;
  double last_plan_replan_t_ = -1e9;
  std::vector<double> solve_ms_;
  double tracking_squares_ = 0.0;
  bool ended_ = false;
  FlightLog log_;
};

void FlightSimulation::PlanReference(const std::string& reason) {
  FlightSummary& summary = log_.summary;
  const auto started = Clock::now();
  FlightReference record;
  record.t_s = Now();
  record.reason = reason;
  const VehicleState& now = vehicle_->state();
  Eigen::Vector3d from = now.position_m;
  if (!IsTraversable(sensor_.known_esdf(), sensor_.known_map().spec().VoxelOf(from),
                     options_.reference.astar)) {
    const auto nearest = NearestTraversable(sensor_.known_esdf(), from, options_.reference.astar,
                                            options_.start_search_radius_m);
    if (nearest) from = *nearest;
  }
  if (!plan_.empty()) UpdateRouteProgress(PlanFeedState().theta_s);
  ReferencePlan result = route_ ? planner_.PlanAlongRoute(from, *route_, route_progress_m_)
                                : planner_.Plan(from, SearchGoal(from));
  record.ok = result.ok();
  record.message = result.astar.message;
  record.plan_ms = MsSince(started);
  record.astar_ms = result.astar.time_ms;
  record.mpc_iterations = result.mpc.iterations;
  record.clearance_retries = result.clearance_retries;
  summary.reference_ms += record.plan_ms;
  next_reference_tick_ =
      tick_ + std::max<int64_t>(1, std::llround(options_.reference_period_s / period_));
  if (!record.ok) {
    ++summary.reference_failures;
    ++consecutive_failures_;
    log_.references.push_back(std::move(record));
    if (consecutive_failures_ >= options_.max_reference_failures || !reference_) {
      End(FlightOutcome::kFailure, "no reference could be planned: " + result.astar.message);
    }
    return;
  }
  consecutive_failures_ = 0;
  if (!log_.references.empty()) {
    ++summary.replans;
    if (reason == "collision" || reason == "plan") ++summary.collision_replans;
  }
  record.reference = result.reference;
  log_.references.push_back(std::move(record));
  reference_arcs_ = result.route.arc_m;
  // The MPCC starts from where the plan has the vehicle now, on the new
  // reference at its start (the vehicle's position), at the progress rate
  // that the current velocity gives along it.
  MpccState state;
  if (!plan_.empty()) {
    state = PlanFeedState();
  } else {
    state.position_m = now.position_m;
    state.velocity_mps = now.velocity_mps;
  }
  const double theta_reached = plan_.empty() ? 0.0 : state.theta_s;
  const Eigen::Vector3d progress_point =
      reference_ ? reference_->Position(theta_reached) : now.position_m;
  reference_ = std::make_unique<ReferenceTrajectory>(std::move(result.reference));
  state.theta_rate =
      std::min(reference_->ProgressRate(0.0, state.velocity_mps), options_.mpcc.max_progress_rate);
  state.theta_acceleration = 0.0;
  state.theta_s = 0.0;
  if (local_) {
    state.theta_s = local_->SetReference(*reference_, theta_reached, progress_point);
  } else {
    local_ = planner_entry_.make({local_field_, sensor_.known_map(), *reference_, options_});
  }
  SolvePlan(state);
}

void FlightSimulation::FollowVehicle() {
  if (!windowed_) return;
  const Eigen::Vector3i offset = WindowFollowOffset(*world_, sensor_.known_map().spec(),
                                                    vehicle_->state().position_m, options_);
  if (offset == Eigen::Vector3i::Zero()) return;
  sensor_.ShiftWindow(offset);
  truth_window_->Shift(offset);
  ++log_.summary.window_shifts;
  map_changed_ = true;
  if (local_) local_->MapChanged();
}

Eigen::Vector3d FlightSimulation::SearchGoal(const Eigen::Vector3d& from) const {
  if (!windowed_) return goal_;
  return WindowSearchGoal(world_->spec(), sensor_.known_map().spec(), sensor_.known_esdf(), from,
                          goal_, options_);
}

MpccState FlightSimulation::PlanFeedState() const {
  // At a knot (the regular case): the plan's own state there, theta included.
  const double tau = Now() - plan_t_;
  const int k = static_cast<int>(std::lround(tau / dt_));
  MpccState s;
  if (std::abs(tau - k * dt_) < 1e-9 && k < static_cast<int>(plan_.size())) {
    const MpccKnotSample& knot = plan_[k];
    s.position_m = knot.position_m;
    s.velocity_mps = knot.velocity_mps;
    s.acceleration_mps2 = knot.acceleration_mps2;
    s.theta_s = knot.theta_s;
    s.theta_rate = knot.theta_rate;
    s.theta_acceleration = knot.theta_acceleration;
    return s;
  }
  const VehicleCommand c = SamplePlan(plan_, dt_, tau);
  s.position_m = c.position_m;
  s.velocity_mps = c.velocity_mps;
  s.acceleration_mps2 = c.acceleration_mps2;
  const MpccKnotSample& knot =
      plan_[std::min<size_t>(static_cast<size_t>(std::max(k, 0)), plan_.size() - 1)];
  s.theta_s = knot.theta_s;
  s.theta_rate = knot.theta_rate;
  s.theta_acceleration = knot.theta_acceleration;
  return s;
}

void FlightSimulation::SolvePlan(const MpccState& initial) {
  FlightSummary& summary = log_.summary;
  FlightPlan record;
  record.t_s = Now();
  record.reference_index = static_cast<int>(log_.references.size()) - 1;
  UpdateRouteProgress(initial.theta_s);
  record.summary = local_->Solve(initial);
  record.knots = local_->Horizon();
  ++summary.mpcc_solves;
  if (!record.summary.usable()) ++summary.mpcc_failures;
  solve_ms_.push_back(record.summary.solve_ms);
  plan_ = record.knots;
  plan_t_ = Now();
  next_mpcc_tick_ = tick_ + std::lround(dt_ / period_);
  log_.plans.push_back(std::move(record));
}

void FlightSimulation::Record() {
  const VehicleState& s = vehicle_->state();
  log_.flown.samples.push_back(s);
  const Eigen::Vector3d planned = SamplePlan(plan_, dt_, Now() - plan_t_).position_m;
  log_.planned_positions.push_back(planned);
  const double error = (planned - s.position_m).norm();
  tracking_squares_ += error * error;
  log_.summary.tracking_max_m = std::max(log_.summary.tracking_max_m, error);
}

void FlightSimulation::CheckEnd() {
  const VehicleState& s = vehicle_->state();
  const double clearance = truth_.Distance(s.position_m);
  log_.clearance_m.push_back(clearance);
  const double distance = DistanceToGo();
  if (clearance < options_.body_radius_m) {
    End(FlightOutcome::kCollision, "collision at t = " + std::to_string(Now()) +
                                       " s: " + std::to_string(clearance) + " m from an obstacle");
  } else if (distance <= options_.goal_tolerance_m &&
             s.velocity_mps.norm() <= options_.goal_max_speed_mps) {
    End(FlightOutcome::kGoal, "goal reached");
  } else if (Now() >= options_.max_flight_time_s) {
    End(FlightOutcome::kTimeout, "timeout after " + std::to_string(options_.max_flight_time_s) +
                                     " s, " + std::to_string(distance) + " m to go");
  } else if (Now() - best_distance_t_ >= options_.stuck_time_s) {
    End(FlightOutcome::kStuck, "stuck " + std::to_string(distance) + " m to go: no " +
                                   std::to_string(options_.stuck_progress_m) + " m closer in " +
                                   std::to_string(options_.stuck_time_s) + " s");
  }
  if (distance < best_distance_ - options_.stuck_progress_m) {
    best_distance_ = distance;
    best_distance_t_ = Now();
  }
}

FlightLog FlightSimulation::Run() {
  FlightSummary& summary = log_.summary;
  const int64_t sensing_ticks =
      std::max<int64_t>(1, std::llround(options_.sensing.period_s / period_));
  const int64_t progress_ticks =
      std::max<int64_t>(1, std::llround(options_.progress_period_s / period_));
  log_.flown.has_velocity = log_.flown.has_acceleration = log_.flown.has_orientation = true;
  log_.flown.velocity_source = log_.flown.acceleration_source = "flown";
  while (!ended_) {
    if (tick_ % sensing_ticks == 0) FollowVehicle();
    const VehicleState& now = vehicle_->state();
    if (tick_ % sensing_ticks == 0) {
      const SensingUpdate update = sensor_.Sense(now.position_m, YawOf(now.orientation));
      summary.revealed_voxels += update.revealed_voxels;
      summary.sensing_ms += update.update_ms;
      map_changed_ = map_changed_ || update.map_changed;
      if (update.map_changed && local_) local_->MapChanged();
    }
    if (!reference_ || tick_ >= next_reference_tick_) {
      PlanReference(reference_ ? "periodic" : "start");
      if (ended_) break;
      map_changed_ = false;
    } else if (map_changed_) {
      map_changed_ = false;
      if (ReferenceCollides(*reference_, PlanFeedState().theta_s, sensor_.known_map())) {
        PlanReference("collision");
        if (ended_) break;
      }
    }
    if (tick_ >= next_mpcc_tick_) {
      MpccState initial = PlanFeedState();
      if ((initial.position_m - now.position_m).norm() > options_.plan_reset_error_m) {
        ++summary.plan_resets;
        initial.position_m = now.position_m;
        initial.velocity_mps = now.velocity_mps;
        initial.acceleration_mps2 = now.acceleration_mps2;
        local_->ResetWarmStart();
      }
      SolvePlan(initial);
      if (options_.replan_when_plan_enters_obstacle && PlanEntersObstacle() &&
          Now() - last_plan_replan_t_ >= options_.plan_replan_interval_s) {
        last_plan_replan_t_ = Now();
        PlanReference("plan");
        if (ended_) break;
      }
    }
    VehicleCommand command = SamplePlan(plan_, dt_, Now() - plan_t_);
    if (command.velocity_mps.head<2>().norm() > 0.2) {
      yaw_ = std::atan2(command.velocity_mps.y(), command.velocity_mps.x());
    }
    command.yaw_rad = yaw_;
    vehicle_->Step(command, period_);
    ++tick_;
    Record();
    CheckEnd();
    if (options_.progress && tick_ % progress_ticks == 0) {
      FlightProgress p;
      p.t_s = Now();
      p.distance_to_goal_m = DistanceToGo();
      p.speed_mps = vehicle_->state().velocity_mps.norm();
      p.references = static_cast<int>(log_.references.size());
      options_.progress(p);
    }
  }
  summary.flight_time_s = Now();
  const TrajectoryMetrics metrics =
      ComputeTrajectoryMetrics(log_.flown, windowed_ ? nullptr : &truth_);
  summary.path_length_m = metrics.path_length_m;
  summary.mean_speed_mps = metrics.mean_speed_mps;
  summary.max_speed_mps = metrics.max_speed_mps;
  summary.max_acc_mps2 = metrics.max_acceleration_mps2;
  summary.jerk_integral = metrics.jerk_integral;
  if (windowed_) {
    // The window's field holds the flight's last stretch only: the clearance
    // of each sample, read when it was flown.
    summary.min_clearance_m =
        log_.clearance_m.empty()
            ? truth_.Distance(vehicle_->state().position_m)
            : *std::min_element(log_.clearance_m.begin(), log_.clearance_m.end());
  } else {
    summary.min_clearance_m = log_.flown.empty() ? truth_.Distance(vehicle_->state().position_m)
                                                 : metrics.min_clearance_m;
  }
  if (route_) {
    std::vector<Eigen::Vector3d> flown = {log_.flown.empty() ? vehicle_->state().position_m
                                                             : log_.flown.samples[0].position_m};
    for (const TrajectorySample& sample : log_.flown.samples) flown.push_back(sample.position_m);
    summary.route_length_m = route_->length_m();
    summary.route_progress_m = route_progress_m_;
    summary.route_coverage_m = FarthestDistance(route_->points(), flown);
  }
  const size_t n = log_.flown.size();
  summary.tracking_rms_m = n > 0 ? std::sqrt(tracking_squares_ / static_cast<double>(n)) : 0.0;
  const SampleStatistics solves = ComputeStatistics(solve_ms_);
  summary.mpcc_solve_ms_median = solves.median;
  summary.mpcc_solve_ms_p99 = solves.p99;
  summary.mpcc_solve_ms_max = solves.max;
  return std::move(log_);
}

}  // namespace

namespace {

// Fly on `world` (the true map; `dense`, its grid when the caller has one)
// with its ESDF given, or computed (and timed) when null and the window is
// the whole map.
FlightLog FlyWith(std::shared_ptr<const SparseOccupancy> world, const OccupancyGrid* dense,
                  const Esdf* true_esdf, const FlightMission& mission, const FlightOptions& options,
                  const PlannerRegistry* planners) {
  std::optional<PlannerRegistry> built_in;
  if (planners == nullptr) built_in = PlannerRegistry::BuiltIn();
  const PlannerRegistry& registry = planners != nullptr ? *planners : *built_in;
  std::string error;
  if (!options.IsValid(&error) || !registry.Check(options, &error)) throw Error(error);
  const GridSpec& spec = world->spec();
  if (!mission.start_m.allFinite() || !spec.Contains(mission.start_m)) {
    throw Error("flight: the start lies outside the map");
  }
  if (!mission.goal_m.allFinite() || !spec.Contains(mission.goal_m)) {
    throw Error("flight: the goal lies outside the map");
  }
  if (mission.route) {
    const auto& points = mission.route->points();
    for (size_t i = 0; i < points.size(); ++i) {
      if (!spec.Contains(points[i])) {
        throw Error("flight: route point " + std::to_string(i + 1) + " lies outside the map");
      }
    }
  }
  // Windowed (even when the window covers the whole map: then it never
  // moves, and the flight is the dense one, bit for bit), or dense.
  const bool windowed = spec.NumVoxels() > options.max_dense_voxels;
  const GridSpec window = FlightWindow(spec, mission.start_m, options);
  if (window != spec && !(options.reference.local_range_m > 0.0)) {
    throw Error("flight: a map of " + spec.DimsString() +
                " voxels is flown through a window, which needs a local reference "
                "(reference.local_range_m above 0)");
  }
  if (windowed) true_esdf = nullptr;  // The window keeps its own.
  if (true_esdf != nullptr) {
    if (true_esdf->spec() != spec) throw Error("flight: the true ESDF's grid is not the map's");
    const std::vector<float>& values = true_esdf->values();
    for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
      if ((values[static_cast<size_t>(i)] < 0.0f) != dense->IsOccupied(i)) {
        throw Error("flight: the true ESDF's sign disagrees with the map at voxel " +
                    std::to_string(i) + ": not the map's ESDF");
      }
    }
  }
  const auto wall_start = Clock::now();
  std::optional<Esdf> computed;
  std::optional<OccupancyGrid> grid;
  if (!windowed && true_esdf == nullptr) {
    if (dense == nullptr) {
      world->CopyInto(&grid.emplace(spec));
      dense = &*grid;
    }
    true_esdf = &computed.emplace(Esdf::Compute(*dense));
  }
  FlightSimulation simulation(world, true_esdf, window, mission, options,
                              registry.Planner(options.planner));
  FlightLog log = simulation.Run();
  log.summary.sim_wall_s = MsSince(wall_start) / 1000.0;  // With the set-up (true ESDF).
  return log;
}

}  // namespace

FlightLog Fly(const OccupancyGrid& true_map, const FlightMission& mission,
              const FlightOptions& options, const PlannerRegistry* planners) {
  return FlyWith(std::make_shared<const SparseOccupancy>(SparseOccupancy::FromGrid(true_map)),
                 &true_map, nullptr, mission, options, planners);
}

FlightLog Fly(const OccupancyGrid& true_map, const Esdf& true_esdf, const FlightMission& mission,
              const FlightOptions& options, const PlannerRegistry* planners) {
  return FlyWith(std::make_shared<const SparseOccupancy>(SparseOccupancy::FromGrid(true_map)),
                 &true_map, &true_esdf, mission, options, planners);
}

FlightLog Fly(std::shared_ptr<const SparseOccupancy> true_map, const FlightMission& mission,
              const FlightOptions& options, const PlannerRegistry* planners) {
  return FlyWith(std::move(true_map), nullptr, nullptr, mission, options, planners);
}

FlightLog Fly(const OccupancyGrid& true_map, const Eigen::Vector3d& start_m,
              const Eigen::Vector3d& goal_m, const FlightOptions& options) {
  return Fly(true_map, FlightMission::ToGoal(start_m, goal_m), options);
}

}  // namespace eva
