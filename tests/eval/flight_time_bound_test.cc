// The flight-time lower bound against closed forms: straight lines (with and
// without reaching the speed limit, ending at rest or at a speed) and a
// circular arc, where |a| <= a_max gives u^2(s) = (a / kappa) sin(2 kappa s)
// until the curvature limit a / kappa.
#include "eva/eval/flight_time_bound.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "eva/eval/mission_time_bounds.h"
#include "eva/eval/suite_runner.h"
#include "eva/map/map_generators.h"
#include "test_util.h"

namespace eva {
namespace {

std::vector<Eigen::Vector3d> Line(double length_m, double step_m) {
  std::vector<Eigen::Vector3d> p;
  const int n = static_cast<int>(std::lround(length_m / step_m));
  for (int i = 0; i <= n; ++i) p.emplace_back(i * length_m / n, 0.0, 1.0);
  return p;
}

// The suite `yaml`, written to a scratch folder `name` and read back.
Suite WriteSuite(const std::string& name, const std::string& yaml) {
  const std::string dir = test::ScratchDir(name);
  std::ofstream(dir + "/suite.yaml") << yaml;
  return ReadSuite(dir + "/suite.yaml");
}

// Every run's bound from `bounds` against its own, computed alone; the own
// bounds' times by seed and variant.
std::map<uint32_t, std::map<std::string, double>> ExpectSharedBoundsAreOwn(
    const Suite& suite, MissionTimeBounds* bounds) {
  SuiteWorlds worlds(suite);
  std::map<uint32_t, std::map<std::string, double>> by_seed;
  for (const SuiteRun& run : SuiteRuns(suite, suite.seeds, {})) {
    const SuiteWorld world = worlds.Make(run);
    const FlightOptions options = SuiteRunOptions(suite, run);
    const MissionTimeBound shared = bounds->Get(run, world, options);
    const MissionTimeBound own =
        ComputeMissionTimeBound(world.map, world.start_m, world.goal_m, options);
    const std::string name = suite.scenarios[run.scenario].name + " " +
                             suite.variants[run.variant].name + " " + std::to_string(run.seed);
    EXPECT_TRUE(own.ok) << name << ": " << own.message;
    EXPECT_EQ(shared.time_s, own.time_s) << name;
    EXPECT_EQ(shared.path_length_m, own.path_length_m) << name;
    by_seed[run.seed][suite.variants[run.variant].name] = own.time_s;
  }
  return by_seed;
}

TEST(MinimumTimeAlongPath, StraightLineClosedForms) {
  PathTimeLimits limits;  // 3 m/s, 6 m/s^2.
  const double v = 3.0, a = 6.0;
  // Long enough to cruise: D / v + v / a.
  EXPECT_NEAR(MinimumTimeAlongPath(Line(20.0, 0.01), limits), 20.0 / v + v / a, 2e-3);
  // Too short to reach the limit: 2 sqrt(D / a).
  EXPECT_NEAR(MinimumTimeAlongPath(Line(1.0, 0.001), limits), 2.0 * std::sqrt(1.0 / a), 1e-3);
  // Ending at 0.5 m/s: accelerate, cruise, brake to 0.5 m/s.
  limits.end_speed_mps = 0.5;
  const double vf = 0.5, d = 20.0;
  const double expected =
      v / a + (v - vf) / a + (d - v * v / (2 * a) - (v * v - vf * vf) / (2 * a)) / v;
  EXPECT_NEAR(MinimumTimeAlongPath(Line(d, 0.01), limits), expected, 2e-3);
}

// Per-axis limits: along x the box allows v and a exactly; along the xy
// diagonal sqrt(2) v and sqrt(2) a; an end speed of infinity leaves the end
// free (cruising over it: D / V + V / (2 A)).
TEST(MinimumTimeAlongPath, PerAxisLimitsAlongTheTangent) {
  PathTimeLimits limits;
  limits.per_axis = true;
  const double v = 3.0, a = 6.0, d = 20.0;
  EXPECT_NEAR(MinimumTimeAlongPath(Line(d, 0.01), limits), d / v + v / a, 2e-3);
  std::vector<Eigen::Vector3d> diagonal;
  for (const Eigen::Vector3d& p : Line(d, 0.01)) {
    diagonal.emplace_back(p.x() / std::sqrt(2.0), p.x() / std::sqrt(2.0), 1.0);
  }
  const double vd = std::sqrt(2.0) * v, ad = std::sqrt(2.0) * a;
  EXPECT_NEAR(MinimumTimeAlongPath(diagonal, limits), d / vd + vd / ad, 2e-3);
  limits.end_speed_mps = HUGE_VAL;
  EXPECT_NEAR(MinimumTimeAlongPath(Line(d, 0.01), limits), d / v + v / (2.0 * a), 2e-3);
}

TEST(MinimumTimeAlongPath, CircularArcUnderTheAccelerationNorm) {
  const double radius = 2.0, kappa = 1.0 / radius, a = 6.0;
  const double arc_m = 3.0 * M_PI * radius / 2.0;  // Three quarters of a turn.
  std::vector<Eigen::Vector3d> p;
  const int n = 20000;
  for (int i = 0; i <= n; ++i) {
    const double phi = (arc_m / radius) * i / n;
    p.emplace_back(radius * std::cos(phi), radius * std::sin(phi), 1.0);
  }
  PathTimeLimits limits;
  limits.max_speed_mps = 100.0;  // Only the curvature limit sqrt(a R) = 3.46 m/s binds.
  // Independent: accelerate along u^2 = (a / kappa) sin(2 kappa s) for s up to
  // pi / (4 kappa), cruise at sqrt(a / kappa), brake symmetrically. The
  // acceleration phase's time, with s = w^2 (no singularity at 0).
  const double s_star = M_PI / (4.0 * kappa);
  double t_accel = 0.0;
  const int m = 200000;
  const double w_end = std::sqrt(s_star);
  for (int i = 0; i < m; ++i) {
    const double w = (i + 0.5) * w_end / m;
    t_accel += 2.0 * w / std::sqrt((a / kappa) * std::sin(2.0 * kappa * w * w)) * (w_end / m);
  }
  const double expected = 2.0 * t_accel + (arc_m - 2.0 * s_star) / std::sqrt(a / kappa);
  EXPECT_NEAR(MinimumTimeAlongPath(p, limits), expected, 0.01 * expected);
}

TEST(MissionTimeBound, BelowTheFlightsOnAForest) {
  MapGeneratorOptions o;
  o.density_per_m2 = 0.16;
  const GeneratedMap map = GenerateMap(MapKind::kForest, o, "map.pcd");
  const OccupancyGrid grid = GeneratedMapGrid(map, 0.0);
  FlightOptions options;
  const MissionTimeBound bound =
      ComputeMissionTimeBound(grid, map.scenario.start_m, map.scenario.goal_m, options);
  ASSERT_TRUE(bound.ok) << bound.message;
  // 38 m at 3 m/s with the goal tolerance: at least 37.5 / 3 s, and the
  // forest's bends cost a little more.
  EXPECT_GT(bound.path_length_m, 37.4);
  EXPECT_GT(bound.time_s, bound.path_length_m / 3.0);
  EXPECT_LT(bound.time_s, bound.path_length_m / 3.0 + 2.0);
  const FlightLog log = Fly(grid, map.scenario.start_m, map.scenario.goal_m, options);
  ASSERT_EQ(log.summary.outcome, FlightOutcome::kGoal);
  EXPECT_GE(log.summary.flight_time_s, bound.time_s);
}

// A sweep computes the bound once per map for the variants that do not
// change what it depends on: every run's bound is still its own (computed
// here from the run's own options), and the variant with another speed limit
// gets another one.
TEST(MissionTimeBound, ASweepsSharedBoundsAreEachRunsOwn) {
  const Suite suite = WriteSuite("shared_bounds", R"(name: bounds
seeds: 2
scenarios:
  - name: forest
    generator: {kind: forest, density: 0.16, size: [12, 5, 3]}
variants:
  - {name: eva}
  - {name: no-easa, config: {mpcc: {use_easa: false}}}
  - {name: slower, config: {mpcc: {max_speed_mps: 2.0}}}
)");
  const std::vector<SuiteRun> runs = SuiteRuns(suite, suite.seeds, {});
  SuiteRunnerOptions options;
  options.jobs = 2;
  const std::vector<RunRecord> records = RunSuite(suite, runs, options);
  ASSERT_EQ(records.size(), 6u);
  SuiteWorlds worlds(suite);
  for (size_t k = 0; k < runs.size(); ++k) {
    const SuiteWorld world = worlds.Make(runs[k]);
    const MissionTimeBound own = ComputeMissionTimeBound(world.map, world.start_m, world.goal_m,
                                                         SuiteRunOptions(suite, runs[k]));
    ASSERT_TRUE(own.ok) << own.message;
    EXPECT_EQ(records[k].lower_bound_s, own.time_s) << records[k].variant << records[k].seed;
  }
  // Per seed: eva and no-easa share, slower differs.
  for (uint32_t seed = 1; seed <= 2; ++seed) {
    std::map<std::string, double> by_variant;
    for (const RunRecord& r : records) {
      if (r.seed == seed) by_variant[r.variant] = r.lower_bound_s;
    }
    EXPECT_EQ(by_variant["eva"], by_variant["no-easa"]);
    EXPECT_GT(by_variant["slower"], by_variant["eva"] * 1.2);
  }
}

// The seeds of a world that does not depend on them (the gate map; the seed
// draws only the vehicle's noise) share one bound; the forests' seeds draw
// other maps and get their own. Every bound equals the run's own.
TEST(MissionTimeBound, SeedsOfOneWorldShareOneBound) {
  const Suite suite = WriteSuite("seed_bounds", R"(name: bounds
seeds: 3
scenarios:
  - name: forest
    generator: {kind: forest, density: 0.16, size: [12, 5, 3]}
  - name: gate
    generator: {kind: gate, size: [12, 5, 3]}
    noise: {position_m: 0.02}
variants:
  - {name: eva}
)");
  MissionTimeBounds bounds;
  ExpectSharedBoundsAreOwn(suite, &bounds);
  EXPECT_EQ(bounds.computed(), 3 + 1);
}

// eva's and the `original` profile's bounds plan other references (the
// original's guide points and interpolation) along one A* search, made once
// per world; each bound still equals the run's own, computed alone.
TEST(MissionTimeBound, BoundsWithOtherReferencesShareTheSearch) {
  const Suite suite = WriteSuite("shared_searches", R"(name: bounds
seeds: 2
scenarios:
  - name: forest
    generator: {kind: forest, density: 0.16, size: [12, 5, 3]}
variants:
  - {name: eva}
  - {name: original, config: {planner: {profile: original}}}
  - {name: wider, config: {reference: {astar_clearance_m: 0.4}}}
)");
  MissionTimeBounds bounds;
  const auto by_seed = ExpectSharedBoundsAreOwn(suite, &bounds);
  EXPECT_EQ(bounds.computed(), 2 * 3);  // Every variant its own bound ...
  EXPECT_EQ(bounds.searched(), 2 * 2);  // ... and the clearance its own search.
  for (const auto& [seed, bound] : by_seed) {
    EXPECT_NE(bound.at("eva"), bound.at("original")) << seed;
  }
}

}  // namespace
}  // namespace eva
