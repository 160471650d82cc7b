// Fly: the paper's receding-horizon planner flown offline in closed loop
// (Sec. V-A), deterministically, in discrete time, with no threads.
//
// The mission is a start and a goal (each reference is an A* path to the
// goal), or a route (route.h: the path a logged flight took, or waypoints),
// which the references follow in order (route_guide.h) from the vehicle's
// progress along it, the goal being the route's end. The progress is the
// route point nearest to the vehicle, searched forward from where the
// current reference joined the route up to where the local planner's own
// progress theta has reached on it (each reference knot knows the arc
// length of its guide point): the route is flown in order and whole, loops
// and figure-eights included, never short-cut, and a reference never skips
// the route between the vehicle and the planner's carrot. (An unbounded
// forward search stalls where the smoothed reference cuts a hairpin of the
// route: on EuRoC V1_02 it stopped at 1.2 m of 75.8 while the vehicle flew
// on.) The distance to go is the route left plus the vehicle's distance to
// the route there.
//
// One tick per control period (10 ms):
//   1. sensing, every sensing.period_s (sensing.h);
//   2. the reference (A* + Low-level MPC, reference_planner.h) is planned
//      from the vehicle's position to the goal at the start, every
//      reference_period_s (2 s), and at once when the remaining reference
//      passes through an occupied voxel of the map as known now (checked
//      each tick in which the known map has changed, i.e. at 100 Hz), and
//      (eva's addition, replan_when_plan_enters_obstacle) when the local
//      plan's first half enters a known obstacle;
//   3. the local planner, the High-level MPCC (high_level_mpcc.h) or, for
//      the baseline, the SDDM governor (sddm_governor.h), or any planner of
//      the registry (planner_registry.h), is solved every
//      mpcc.dt_s (50 ms) and after every new reference, warm-started. As the authors'
//      planner, each solve starts from the previous plan's state at that time
//      (the plan feeds the plan; the vehicle's own state enters at the start,
//      at reference replans, and when it is more than plan_reset_error_m
//      from the plan);
//   4. the command is the latest plan at this time (position, velocity,
//      acceleration and jerk; yaw along the horizontal velocity), and the
//      vehicle (vehicle.h) advances by the control period.
// The map: a map of at most max_dense_voxels voxels is known and sensed
// whole (its fields cover it). A larger one, any extent (a sparse map:
// sparse_occupancy.h), through a window of window_m x window_m x
// window_height_m around the vehicle on its lattice (or the whole map along
// an axis where it is smaller: a window covering it never moves, and the
// flight is the dense one, bit for bit), which moves when the
// vehicle is window_shift_m from its centre (the known map, the true map's
// field for collisions and clearance, and, with unknown_is_occupied, the
// local one: Sensor::ShiftWindow, Esdf::ShiftWindow; exact below
// sensing.esdf_update_radius_m, which the planner reads). A* then searches
// the window, towards the goal or, when the goal lies beyond the window's
// inside (the window less that radius and half a metre), towards the point
// where the straight line to the goal leaves it; a route's references stay
// within their local range of it. The flight is the same as with the whole
// map when the window holds all the planner reads (docs/design.md, "Flights
// of any length").
//
// The flight ends with one of: goal (the distance to go within
// goal_tolerance_m, slower than goal_max_speed_mps), collision (the true
// map's ESDF at the vehicle's centre below body_radius_m), stuck (the
// distance to go not down by stuck_progress_m within stuck_time_s), timeout
// (max_flight_time_s) or
// failure (no reference could be planned max_reference_failures times in a
// row). Every plan is kept in the log.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eva/log/trajectory.h"
#include "eva/map/occupancy_grid.h"
#include "eva/map/sparse_occupancy.h"
#include "eva/path/route.h"
#include "eva/plan/high_level_mpcc.h"
#include "eva/plan/reference_planner.h"
#include "eva/plan/sddm_governor.h"
#include "eva/sim/quadrotor_vehicle.h"
#include "eva/sim/sensing.h"
#include "eva/sim/vehicle.h"

namespace eva {

enum class VehicleKind { kIdeal, kQuadrotor };
VehicleKind ParseVehicleKind(const std::string& name);  // "ideal" or "quadrotor".
std::string VehicleKindName(VehicleKind kind);

enum class FlightOutcome { kGoal, kCollision, kStuck, kTimeout, kFailure };
std::string FlightOutcomeName(FlightOutcome outcome);  // goal|collision|stuck|timeout|failure

// What to fly: from start_m to goal_m, or along a route (its first point to
// its last).
struct FlightMission {
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_m = Eigen::Vector3d::Zero();
  std::optional<Route> route;

  static FlightMission ToGoal(const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m);
  static FlightMission AlongRoute(const Route& route);
};

struct FlightProgress {
  double t_s = 0.0;
  double distance_to_goal_m = 0.0;  // The distance to go (along the route, if any).
  double speed_mps = 0.0;
  int references = 0;
};

class PlannerRegistry;

struct FlightOptions {
  ReferencePlannerOptions reference = DefaultReferenceOptions();
  // The local planner and the profile its options came from, by their names
  // in the planner registry (planner_registry.h): mpcc or sddm; default or
  // original. Setting `profile` records it; ProfileOptions() applies one.
  std::string planner = "mpcc";
  std::string profile = "default";
  HighLevelMpccOptions mpcc = DefaultMpccOptions();  // Its dt_s is the loop's planning period.
  SddmOptions sddm;  // With planner sddm; its dt_s must equal mpcc.dt_s.
  SensingOptions sensing;
  VehicleKind vehicle = VehicleKind::kIdeal;
  QuadrotorOptions quadrotor;
  double control_period_s = 0.01;  // Commands and the reference check (100 Hz).
  double reference_period_s = 2.0;
  // The planner sees the map inflated by sensing.inflation_radius_m (0.1 m):
  // its configuration space for a vehicle of that radius. A collision is the
  // body touching a true obstacle, the centre nearer than this radius; keep
  // it equal to the inflation (a larger body needs a larger inflation).
  double body_radius_m = 0.1;
  double goal_tolerance_m = 0.5;
  double goal_max_speed_mps = 0.5;
  double stuck_time_s = 5.0;
  double stuck_progress_m = 0.5;
  double max_flight_time_s = 120.0;
  double plan_reset_error_m = 1.0;
  // eva's addition to the paper's triggers: replan the reference when a knot
  // of the local plan's first half (1 s) lies inside a known (inflated)
  // obstacle, at most every plan_replan_interval_s (the MPCC's collision
  // term is soft; docs/design.md). Off: the paper's loop.
  bool replan_when_plan_enters_obstacle = true;
  double plan_replan_interval_s = 0.2;
  int max_reference_failures = 5;
  // Maps of more voxels are flown through a window of this size (m), moved
  // by window_shift_m (above).
  int max_dense_voxels = 8'000'000;
  double window_m = 32.0;
  double window_height_m = 16.0;
  double window_shift_m = 4.0;
  // How far from the vehicle A* may start when the vehicle itself is closer
  // to an obstacle than the A* clearance.
  double start_search_radius_m = 1.0;
  // Called every progress_period_s of simulated time (the CLI prints it).
  std::function<void(const FlightProgress&)> progress;
  double progress_period_s = 5.0;

  // The loop's reference: the original planner's 10 m local guide, with
  // weighted A* (weight 2) and one clearance re-solve instead of three
  // (docs/design.md, "The loop's reference").
  static ReferencePlannerOptions DefaultReferenceOptions();
  // Offline, the solves are bounded by their iteration limits; their wall-clock
  // limits are raised (MPCC 5 s, Low-level MPC 10 s, A* 60 s) so that a
  // flight does not depend on how busy the machine was.
  static HighLevelMpccOptions DefaultMpccOptions();
  bool IsValid(std::string* error) const;
};

struct FlightReference {
  double t_s = 0.0;
  std::string reason;  // "start", "periodic", "collision" (the reference) or "plan".
  bool ok = false;
  std::string message;  // A* message when it failed.
  ReferenceTrajectory reference;
  double plan_ms = 0.0;
  double astar_ms = 0.0;
  int mpc_iterations = 0;     // Low-level MPC, all solves.
  int clearance_retries = 0;  // Re-solves with a heavier collision weight.
};

struct FlightPlan {
  double t_s = 0.0;         // When it was solved (its knot 0).
  int reference_index = 0;  // Into FlightLog::references.
  LocalPlanSummary summary;
  std::vector<MpccKnotSample> knots;  // t_s relative to the plan's start.
};

struct FlightSummary {
  FlightOutcome outcome = FlightOutcome::kFailure;
  std::string message;  // One sentence on how it ended.
  double flight_time_s = 0.0;
  double path_length_m = 0.0;
  double mean_speed_mps = 0.0;
  double max_speed_mps = 0.0;
  double min_clearance_m = 0.0;  // True map, vehicle centre.
  double max_acc_mps2 = 0.0;
  double jerk_integral = 0.0;   // m^2/s^5.
  double tracking_rms_m = 0.0;  // Vehicle vs plan position.
  double tracking_max_m = 0.0;
  double mpcc_solve_ms_median = 0.0, mpcc_solve_ms_p99 = 0.0, mpcc_solve_ms_max = 0.0;
  int mpcc_solves = 0;        // Local plans (MPCC or not).
  int mpcc_failures = 0;      // Of which their status was failure.
  int replans = 0;            // References after the first.
  int collision_replans = 0;  // Of which triggered by the reference or plan check.
  int reference_failures = 0;
  int plan_resets = 0;  // MPCC restarted from the vehicle's state.
  int64_t revealed_voxels = 0;
  int window_shifts = 0;  // Moves of the window (0 when the map was known whole).
  // Along a route (zero otherwise): its length, the progress reached along
  // it, and the largest distance from a route point to the flown path.
  double route_length_m = 0.0, route_progress_m = 0.0, route_coverage_m = 0.0;
  double sensing_ms = 0.0;  // Total, sensing and ESDF updates.
  double reference_ms = 0.0;
  double sim_wall_s = 0.0;  // With the set-up (and the true ESDF, when Fly computed it).
};

struct FlightLog {
  Trajectory flown;  // At the control rate; velocity and acceleration "flown".
  std::vector<Eigen::Vector3d> planned_positions;  // The plan's position at each flown sample.
  std::vector<double> clearance_m;  // True map's ESDF at each flown sample (vehicle centre).
  std::vector<FlightReference> references;
  std::vector<FlightPlan> plans;
  FlightSummary summary;
};

// `true_map`: obstacles, not inflated (the planner inflates what it senses).
// The local planner is options.planner of `planners` (the built-in ones when
// null). Throws eva::Error for invalid options, an unknown planner, or a
// start, goal or route point outside the map.
FlightLog Fly(const OccupancyGrid& true_map, const FlightMission& mission,
              const FlightOptions& options, const PlannerRegistry* planners = nullptr);
// The same with the true map's ESDF given: Esdf::Compute(true_map), which a
// caller flying one map several times (a sweep's variants) computes once;
// the summary's sim_wall_s then leaves it out. Throws eva::Error as above,
// and when its grid is not the map's or its sign disagrees with the map's
// occupancy at a voxel.
FlightLog Fly(const OccupancyGrid& true_map, const Esdf& true_esdf, const FlightMission& mission,
              const FlightOptions& options, const PlannerRegistry* planners = nullptr);
// From start_m to goal_m.
FlightLog Fly(const OccupancyGrid& true_map, const Eigen::Vector3d& start_m,
              const Eigen::Vector3d& goal_m, const FlightOptions& options);
// On a sparse map of any extent (its spec the map's lattice and bounds).
FlightLog Fly(std::shared_ptr<const SparseOccupancy> true_map, const FlightMission& mission,
              const FlightOptions& options, const PlannerRegistry* planners = nullptr);

// The grid the flight's fields cover on a map of `map` voxels, the
// vehicle at `position_m`: the map's own when it has at most
// options.max_dense_voxels voxels or fits in the window, else the window
// around the position on the map's lattice, inside the map.
GridSpec FlightWindow(const GridSpec& map, const Eigen::Vector3d& position_m,
                      const FlightOptions& options);
// Memory a flight's fields take per voxel of its window (bytes; the maps,
// fields, A*'s and the transforms' buffers).
double FlightBytesPerVoxel();

}  // namespace eva
