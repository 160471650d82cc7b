// The closed loop: flights reach the goal on the paper's forests with both
// vehicles and both sensing modes, are bit-identical for the same seed, and
// replan at once when a sensed obstacle blocks the reference.
#include "eva/sim/flight.h"

#include <gtest/gtest.h>

#include <cmath>

#include "eva/common/error.h"
#include "eva/map/esdf.h"
#include "eva/map/map_generators.h"
#include "eva/sim/flight_config.h"

namespace eva {
namespace {

struct World {
  OccupancyGrid grid;  // True obstacles, not inflated.
  Eigen::Vector3d start, goal;
};

World Generated(MapKind kind, const MapGeneratorOptions& o) {
  const GeneratedMap map = GenerateMap(kind, o, "map.pcd");
  return {GeneratedMapGrid(map, 0.0), map.scenario.start_m, map.scenario.goal_m};
}

World Forest(double density, uint32_t seed) {
  MapGeneratorOptions o;
  o.density_per_m2 = density;
  o.seed = seed;
  return Generated(MapKind::kForest, o);
}

struct FlightCase {
  double density;
  uint32_t seed;
  VehicleKind vehicle;
  SensingMode sensing;
};

std::string Name(const ::testing::TestParamInfo<FlightCase>& info) {
  const FlightCase& c = info.param;
  return "density" + std::to_string(static_cast<int>(std::lround(c.density * 100))) + "_seed" +
         std::to_string(c.seed) + "_" + VehicleKindName(c.vehicle) + "_" +
         SensingModeName(c.sensing);
}

class ForestFlightTest : public ::testing::TestWithParam<FlightCase> {};

TEST_P(ForestFlightTest, ReachesTheGoalWithoutCollision) {
  const FlightCase& c = GetParam();
  const World w = Forest(c.density, c.seed);
  FlightOptions o;
  o.vehicle = c.vehicle;
  o.sensing.mode = c.sensing;
  const FlightLog log = Fly(w.grid, w.start, w.goal, o);
  const FlightSummary& s = log.summary;
  ASSERT_EQ(s.outcome, FlightOutcome::kGoal) << s.message;
  EXPECT_GE(s.min_clearance_m, o.body_radius_m);
  EXPECT_LE((log.flown.samples.back().position_m - w.goal).norm(), o.goal_tolerance_m);
  // 38 m at up to 3 m/s: at least 12.7 s, and no dawdling.
  EXPECT_GT(s.flight_time_s, 38.0 / 3.2);
  EXPECT_LT(s.flight_time_s, 30.0);
  EXPECT_LT(s.max_speed_mps, 3.0 * 1.1);
  EXPECT_GE(s.path_length_m, 38.0 - o.goal_tolerance_m);
  EXPECT_EQ(s.mpcc_failures, 0);
  EXPECT_GE(s.replans, 5);  // Every 2 s at least.
  if (c.vehicle == VehicleKind::kIdeal) {
    EXPECT_LT(s.tracking_max_m, 1e-9);
  } else {
    EXPECT_GT(s.tracking_rms_m, 0.005);  // A real vehicle lags...
    EXPECT_LT(s.tracking_rms_m, 0.1);    // ...by centimetres (original: RMS 0.04 m).
  }
  if (c.sensing == SensingMode::kRange) {
    EXPECT_GT(s.revealed_voxels, 0);
  }
  // Every plan is kept: one per MPCC step, knots 0 .. N.
  EXPECT_EQ(static_cast<int>(log.plans.size()), s.mpcc_solves);
  EXPECT_GE(s.mpcc_solves, static_cast<int>(s.flight_time_s / o.mpcc.dt_s));
  EXPECT_EQ(log.plans.front().knots.size(), static_cast<size_t>(o.mpcc.horizon + 1));
  EXPECT_EQ(log.flown.size(), log.planned_positions.size());
}

std::vector<FlightCase> Cases() {
  std::vector<FlightCase> cases;
  for (double density : {0.04, 0.16, 0.28, 0.40}) {
    for (uint32_t seed : {1u, 2u}) {
      for (VehicleKind vehicle : {VehicleKind::kIdeal, VehicleKind::kQuadrotor}) {
        for (SensingMode sensing : {SensingMode::kFull, SensingMode::kRange}) {
          cases.push_back({density, seed, vehicle, sensing});
        }
      }
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(PaperDensities, ForestFlightTest, ::testing::ValuesIn(Cases()), Name);

// The baseline in the same loop, sensing and vehicle: it reaches the goal
// without collision, and slower than EVA on the same forest (the paper's
// benchmark: the governor brakes for every obstacle near its ellipsoid).
TEST(FlightTest, SddmFliesTheSameLoopSlowerThanEva) {
  for (const double density : {0.16, 0.40}) {
    const World w = Forest(density, 2);
    FlightOptions o;
    o.vehicle = VehicleKind::kQuadrotor;
    o.sensing.mode = SensingMode::kRange;
    const FlightLog eva = Fly(w.grid, w.start, w.goal, o);
    o.planner = "sddm";
    const FlightLog sddm = Fly(w.grid, w.start, w.goal, o);
    ASSERT_EQ(sddm.summary.outcome, FlightOutcome::kGoal) << sddm.summary.message;
    ASSERT_EQ(eva.summary.outcome, FlightOutcome::kGoal) << eva.summary.message;
    EXPECT_GE(sddm.summary.min_clearance_m, o.body_radius_m);
    EXPECT_GT(sddm.summary.flight_time_s, eva.summary.flight_time_s + 1.0) << density;
    EXPECT_LE(sddm.summary.max_speed_mps, o.sddm.max_speed_mps * 1.1);
    EXPECT_EQ(sddm.plans.front().summary.message.rfind("governor ", 0), 0u);
  }
}

// eva's plan check: a local plan whose first half enters a known obstacle
// replans the reference at once. On the gap map with its block 0.8 m behind
// the wall and EASA off, the vehicle comes through the gap too fast to turn
// and the plans are pulled into the block (every seed and gap width tried
// replans for the plan 5 times; both loops still collide there, which the
// EASA ablation is about). Every such replan follows a plan with a knot of
// its first half inside an obstacle; with the option off, none happens.
// (Whether the check saves a flight depends on the seed: on the 0.40 forests
// it turned a collision into a goal in one of 30 seeds with this solver.)
TEST(FlightTest, ReplansWhenThePlanEntersAKnownObstacle) {
  MapGeneratorOptions g;
  g.size_m = Eigen::Vector3d(16.0, 6.0, 3.0);
  g.gap_width_m = 1.2;
  g.block_distance_m = 0.8;
  const World w = Generated(MapKind::kGap, g);
  FlightOptions o;
  o.vehicle = VehicleKind::kQuadrotor;
  o.sensing.mode = SensingMode::kRange;
  o.mpcc.use_easa = false;
  const FlightLog with_check = Fly(w.grid, w.start, w.goal, o);
  int plan_replans = 0;
  for (const FlightReference& r : with_check.references) {
    if (r.reason != "plan") continue;
    ++plan_replans;
    // The plan solved at that instant (the last one up to it).
    const FlightPlan* last = nullptr;
    for (const FlightPlan& p : with_check.plans)
      if (p.t_s <= r.t_s + 1e-9) last = &p;
    ASSERT_NE(last, nullptr);
    double nearest = HUGE_VAL;
    for (size_t k = 0; k <= last->knots.size() / 2; ++k)
      nearest = std::min(nearest, last->knots[k].distance_m);
    EXPECT_LT(nearest, 0.0) << "plan replan at " << r.t_s << " s";
  }
  EXPECT_GE(plan_replans, 2);
  o.replan_when_plan_enters_obstacle = false;
  const FlightLog without = Fly(w.grid, w.start, w.goal, o);
  for (const FlightReference& r : without.references) EXPECT_NE(r.reason, "plan");
}

// The sparse forest where the shifted warm start settles in a stall (without
// the restart the vehicle stops 37 m from the goal): the MPCC's cold restart
// gets it going.
TEST(FlightTest, AStalledWarmStartIsRestartedCold) {
  const World w = Forest(0.08, 22);
  FlightOptions o;
  o.vehicle = VehicleKind::kQuadrotor;
  o.sensing.mode = SensingMode::kRange;
  const FlightLog restarted = Fly(w.grid, w.start, w.goal, o);
  EXPECT_EQ(restarted.summary.outcome, FlightOutcome::kGoal) << restarted.summary.message;
  int restarts = 0;
  for (const FlightPlan& p : restarted.plans) restarts += p.summary.cold_restart;
  EXPECT_GT(restarts, 0);
  o.mpcc.stall_speed_mps = 0.0;
  const FlightLog stalled = Fly(w.grid, w.start, w.goal, o);
  EXPECT_EQ(stalled.summary.outcome, FlightOutcome::kStuck) << stalled.summary.message;
}

// With unseen space occupied to the local planner, the plans keep to the
// space the sensor has seen (the collision term's threshold from its
// frontier), so they reach less far ahead than with unseen space free, where
// the 2 s horizon at 3 m/s reaches 6 m, beyond the 5 m range; the flights
// still reach the goal without collision, later.
TEST(FlightTest, UnseenSpaceAsOccupiedKeepsThePlansInSeenSpace) {
  for (const double density : {0.16, 0.40}) {
    const World w = Forest(density, 1);
    FlightOptions o;
    o.vehicle = VehicleKind::kQuadrotor;
    o.sensing.mode = SensingMode::kRange;
    const FlightLog free_log = Fly(w.grid, w.start, w.goal, o);
    o.sensing.unknown_is_occupied = true;
    const FlightLog occupied = Fly(w.grid, w.start, w.goal, o);
    for (const FlightLog* log : {&free_log, &occupied}) {
      ASSERT_EQ(log->summary.outcome, FlightOutcome::kGoal) << log->summary.message;
      EXPECT_GE(log->summary.min_clearance_m, o.body_radius_m);
    }
    const auto reach = [](const FlightLog& log, double* max_m, double* min_distance_m) {
      *max_m = 0.0;
      *min_distance_m = 1e9;
      for (const FlightPlan& p : log.plans) {
        *max_m = std::max(*max_m, (p.knots.back().position_m - p.knots.front().position_m).norm());
        for (const MpccKnotSample& k : p.knots) {
          *min_distance_m = std::min(*min_distance_m, k.distance_m);
        }
      }
    };
    double free_reach, free_min, occupied_reach, occupied_min;
    reach(free_log, &free_reach, &free_min);
    reach(occupied, &occupied_reach, &occupied_min);
    // Measured: reach 6.06 / 5.06 m free, 4.50 / 4.22 m occupied; every
    // knot at least 0.25 m inside seen, obstacle-free space.
    EXPECT_GT(free_reach, occupied_reach + 0.5) << density;
    EXPECT_LT(occupied_reach, o.sensing.range_m - 0.25) << density;
    EXPECT_GT(occupied_min, 0.0) << density;
    EXPECT_GT(free_min, 0.0) << density;
    EXPECT_GT(occupied.summary.flight_time_s, free_log.summary.flight_time_s) << density;
  }
}

TEST(FlightTest, SameSeedSameFlightBitForBit) {
  const World w = Forest(0.28, 3);
  FlightOptions o;
  o.vehicle = VehicleKind::kQuadrotor;
  o.sensing.mode = SensingMode::kRange;
  o.quadrotor.position_noise_m = 0.02;
  o.quadrotor.velocity_noise_mps = 0.05;
  o.quadrotor.seed = 9;
  const FlightLog a = Fly(w.grid, w.start, w.goal, o);
  const FlightLog b = Fly(w.grid, w.start, w.goal, o);
  ASSERT_EQ(a.flown.size(), b.flown.size());
  for (size_t i = 0; i < a.flown.size(); ++i) {
    ASSERT_EQ(a.flown.samples[i].position_m, b.flown.samples[i].position_m) << i;
    ASSERT_EQ(a.flown.samples[i].velocity_mps, b.flown.samples[i].velocity_mps) << i;
  }
  o.quadrotor.seed = 10;
  const FlightLog c = Fly(w.grid, w.start, w.goal, o);
  EXPECT_NE(a.flown.samples[a.flown.size() / 2].position_m,
            c.flown.samples[c.flown.size() / 2].position_m);
}

// With the true ESDF given (as a sweep shares it between the variants of a
// world) the flight is the same, clearances included; an ESDF of another
// grid or of another map is refused.
TEST(FlightTest, AGivenTrueEsdfFliesTheSameFlight) {
  const World w = Forest(0.16, 4);
  FlightOptions o;
  o.vehicle = VehicleKind::kQuadrotor;
  o.sensing.mode = SensingMode::kRange;
  const FlightMission mission = FlightMission::ToGoal(w.start, w.goal);
  const FlightLog own = Fly(w.grid, mission, o);
  const Esdf true_esdf = Esdf::Compute(w.grid);
  const FlightLog given = Fly(w.grid, true_esdf, mission, o);
  ASSERT_EQ(own.flown.size(), given.flown.size());
  for (size_t i = 0; i < own.flown.size(); ++i) {
    ASSERT_EQ(own.flown.samples[i].position_m, given.flown.samples[i].position_m) << i;
    ASSERT_EQ(own.clearance_m[i], given.clearance_m[i]) << i;
  }
  EXPECT_EQ(own.summary.min_clearance_m, given.summary.min_clearance_m);
  const World other = Forest(0.16, 5);
  EXPECT_THROW(Fly(w.grid, Esdf::Compute(other.grid), mission, o), Error);
  OccupancyGrid cropped(GridSpec::FromBounds(w.grid.spec().origin_m,
                                             w.grid.spec().MaxCorner() - Eigen::Vector3d(1, 0, 0),
                                             w.grid.spec().resolution_m));
  EXPECT_THROW(Fly(w.grid, Esdf::Compute(cropped), mission, o), Error);
}

// A wall with a door off the centre line, unknown until sensed: the first
// reference runs straight into it, and the tick that senses the wall replans.
TEST(FlightTest, ASensedObstacleOnTheReferenceTriggersAReplanAtOnce) {
  MapGeneratorOptions g;
  g.gate_offset_m = 1.5;
  g.gate_width_m = 1.0;
  const World w = Generated(MapKind::kGate, g);
  FlightOptions o;
  o.sensing.mode = SensingMode::kRange;
  const FlightLog log = Fly(w.grid, w.start, w.goal, o);
  ASSERT_EQ(log.summary.outcome, FlightOutcome::kGoal) << log.summary.message;
  const auto it = std::find_if(log.references.begin(), log.references.end(),
                               [](const FlightReference& r) { return r.reason == "collision"; });
  ASSERT_NE(it, log.references.end());
  // In a sensing tick (every 0.08 s): the same tick that revealed the wall.
  const double ticks = it->t_s / o.sensing.period_s;
  EXPECT_NEAR(ticks, std::round(ticks), 1e-6);
  // Where the wall (its near face at x = -0.1 m) first comes into the 5 m range.
  const size_t sample = static_cast<size_t>(std::lround(it->t_s / o.control_period_s)) - 1;
  const double x = log.flown.samples[sample].position_m.x();
  EXPECT_GT(x, -5.1 - 0.3);
  EXPECT_LT(x, -5.1 + 0.3);
  // And the references before it all went straight through the wall.
  EXPECT_EQ(log.references.front().reason, "start");
  EXPECT_GE(log.summary.collision_replans, 1);
}

TEST(FlightTest, EndsWithTheRightOutcome) {
  const World w = Forest(0.40, 1);
  FlightOptions o;
  o.body_radius_m = 0.6;  // Wider than the forest's gaps allow.
  EXPECT_EQ(Fly(w.grid, w.start, w.goal, o).summary.outcome, FlightOutcome::kCollision);
  o = FlightOptions();
  o.max_flight_time_s = 3.0;
  const FlightLog timeout = Fly(w.grid, w.start, w.goal, o);
  EXPECT_EQ(timeout.summary.outcome, FlightOutcome::kTimeout);
  EXPECT_NEAR(timeout.summary.flight_time_s, 3.0, 1e-9);
  // A goal inside a pillar: no reference can be planned.
  o = FlightOptions();
  const GridSpec& spec = w.grid.spec();
  Eigen::Vector3d blocked = w.goal;
  for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
    if (w.grid.IsOccupied(i)) {
      blocked = spec.Centre(spec.VoxelOfIndex(i));
      break;
    }
  }
  const FlightLog failure = Fly(w.grid, w.start, blocked, o);
  EXPECT_EQ(failure.summary.outcome, FlightOutcome::kFailure);
  EXPECT_NE(failure.summary.message.find("goal"), std::string::npos) << failure.summary.message;
  EXPECT_THROW(Fly(w.grid, {-100, 0, 1}, w.goal, o), Error);
}

TEST(FlightTest, ConfigurationFilesSetOptionsAndNameBadKeys) {
  FlightOptions o;
  ApplyFlightConfigText(
      "mpcc: {use_easa: false, max_speed_mps: 2.0}\nsensing: {mode: range}\n"
      "vehicle: {kind: quadrotor, seed: 7}\nflight: {body_radius_m: 0.2}\n",
      "test.yaml", &o);
  EXPECT_FALSE(o.mpcc.use_easa);
  EXPECT_EQ(o.mpcc.max_speed_mps, 2.0);
  EXPECT_EQ(o.sensing.mode, SensingMode::kRange);
  EXPECT_EQ(o.vehicle, VehicleKind::kQuadrotor);
  EXPECT_EQ(o.quadrotor.seed, 7u);
  EXPECT_EQ(o.body_radius_m, 0.2);
  const auto message = [](const std::string& yaml) {
    FlightOptions options;
    try {
      ApplyFlightConfigText(yaml, "bad.yaml", &options);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("mpcc:\n  max_sped_mps: 2\n"),
            "bad.yaml: field 'mpcc.max_sped_mps' (line 2): unknown option");
  EXPECT_NE(
      message("mpcc: {max_speed_mps: fast}").find("'mpcc.max_speed_mps' (line 1) must be a number"),
      std::string::npos);
  EXPECT_NE(message("controller: {}").find("unknown section"), std::string::npos);
  EXPECT_NE(message("planner: {kind: rrt}").find("unknown planner 'rrt'"), std::string::npos);
  EXPECT_NE(message("sddm: {c2: 0}").find("eigenvalues must be positive"), std::string::npos);
  EXPECT_NE(message("sensing: {mode: lidar}").find("unknown sensing mode"), std::string::npos);
  EXPECT_NE(message("mpcc: {max_speed_mps: -1}").find("limits must be positive"),
            std::string::npos);
  EXPECT_NE(message("mpcc: [1, 2").find("not valid YAML"), std::string::npos);
  EXPECT_GT(FlightConfigKeys().size(), 50u);
}

// A route that ends where it began (a lap of a room, as a logged flight
// often is): flown whole, where a mission to its last point ends at once.
TEST(FlightTest, ARouteIsFlownWholeInOrderEvenWhenItEndsWhereItBegan) {
  MapGeneratorOptions room;
  room.size_m = Eigen::Vector3d(8, 8, 3);
  const World w = Generated(MapKind::kRoom, room);
  // A figure-eight of 2 m lobes at 1.2 m: it crosses itself at the origin.
  std::vector<Eigen::Vector3d> lap;
  for (int i = 0; i <= 800; ++i) {
    const double t = 2.0 * M_PI * i / 800.0;
    lap.emplace_back(2.5 * std::sin(t), 2.0 * std::sin(t) * std::cos(t), 1.2);
  }
  const Route route(lap);
  FlightOptions o;
  const FlightLog log = Fly(w.grid, FlightMission::AlongRoute(route), o);
  const FlightSummary& s = log.summary;
  ASSERT_EQ(s.outcome, FlightOutcome::kGoal) << s.message;
  EXPECT_NEAR(s.route_length_m, route.length_m(), 1e-12);
  EXPECT_GT(s.route_progress_m, route.length_m() - o.goal_tolerance_m);
  EXPECT_GT(s.flight_time_s, route.length_m() / o.mpcc.max_speed_mps);
  // Every route point is near the flown path: both lobes were flown.
  EXPECT_LT(s.route_coverage_m, 0.3);
  EXPECT_NEAR(s.path_length_m, route.length_m(), 0.1 * route.length_m());
  for (double clearance : log.clearance_m) ASSERT_GE(clearance, o.body_radius_m);
  // The same start and goal without the route: the goal at once.
  const FlightLog direct = Fly(w.grid, route.front(), route.back(), o);
  EXPECT_EQ(direct.summary.outcome, FlightOutcome::kGoal);
  EXPECT_LT(direct.summary.flight_time_s, 0.1);
}

// The paper benchmark's EVA grazes (range sensing, quadrotor): after a
// reference change the warm-started plan lay across a pillar and tracking
// pulled it through, the collision term being soft. A plan that enters an
// obstacle is now solved again from the reference (cold) and the one that
// stays clear kept. The flights below collide without it and reach the goal
// with it (seeds 1 to 30 at 0.16, 0.28 and 0.40 have three such flights
// since the EASA term's arithmetic changed in its last bits; the flights
// are chaotic in those bits).
TEST(FlightTest, APlanAcrossAnObstacleIsSolvedAgainFromTheReference) {
  for (const auto& [density, seed] :
       std::vector<std::pair<double, uint32_t>>{{0.16, 11}, {0.16, 18}, {0.28, 11}}) {
    SCOPED_TRACE("density " + std::to_string(density) + " seed " + std::to_string(seed));
    const World w = Forest(density, seed);
    FlightOptions o;
    o.vehicle = VehicleKind::kQuadrotor;
    o.sensing.mode = SensingMode::kRange;
    o.quadrotor.seed = seed;
    const FlightLog log = Fly(w.grid, w.start, w.goal, o);
    EXPECT_EQ(log.summary.outcome, FlightOutcome::kGoal) << log.summary.message;
    EXPECT_GT(log.summary.min_clearance_m, o.body_radius_m + 0.05);
    int restarts = 0;
    for (const FlightPlan& p : log.plans) restarts += p.summary.cold_restart;
    EXPECT_GT(restarts, 0);
    // Without the restart: the graze.
    o.mpcc.restart_when_plan_enters_obstacle = false;
    EXPECT_EQ(Fly(w.grid, w.start, w.goal, o).summary.outcome, FlightOutcome::kCollision);
  }
}

}  // namespace
}  // namespace eva
