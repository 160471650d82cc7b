#include "eva/plan/high_level_mpcc.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "eva/common/error.h"

namespace eva {
namespace {

// A 24 x 6 x 2 m box with one pillar (radius 0.4 m) at (12, 0.7), next to a
// straight reference along y = 0 at z = 1 whose nominal speed is 2 m/s.
class PillarFlight : public ::testing::Test {
 protected:
  PillarFlight() : esdf_(MakeField()), field_(esdf_), reference_(MakeReference()) {}

  static Esdf MakeField() {
    const GridSpec spec = GridSpec::FromBounds({0, -3, 0}, {24, 3, 2}, 0.1);
    OccupancyGrid grid(spec);
    for (int64_t i = 0; i < spec.NumVoxels(); ++i) {
      const Eigen::Vector3d c = spec.Centre(spec.VoxelOfIndex(i));
      if ((c.head<2>() - Eigen::Vector2d(12, 0.7)).norm() < 0.4) grid.SetOccupied(i);
    }
    return Esdf::Compute(grid);
  }
  static ReferenceTrajectory MakeReference() {
    std::vector<Eigen::Vector3d> knots;
    for (int i = 0; i <= 220; ++i) knots.emplace_back(1.0 + 0.1 * i, 0.0, 1.0);
    return ReferenceTrajectory(knots, 0.05);
  }

  struct Flown {
    std::vector<MpccKnotSample> knots;  // The first knot of every plan.
    std::vector<LocalPlanSummary> solves;
  };
  // Receding horizon with an ideal vehicle: every dt the vehicle reaches the
  // plan's first knot and the MPCC is solved again from there.
  Flown Fly(bool use_easa) const {
    HighLevelMpccOptions o;
    o.use_easa = use_easa;
    HighLevelMpcc mpcc(field_, reference_, o);
    MpccState s;
    s.position_m = {1, 0, 1};
    Flown flown;
    for (int step = 0; step < 400 && s.position_m.x() < 21.0; ++step) {
      flown.solves.push_back(mpcc.Solve(s));
      flown.knots.push_back(mpcc.Horizon()[1]);
      s = mpcc.StateAtKnot(1);
    }
    return flown;
  }
  static double MinSpeed(const Flown& f, double x0, double x1) {
    double v = 1e9;
    for (const auto& k : f.knots) {
      if (k.position_m.x() >= x0 && k.position_m.x() <= x1) v = std::min(v, k.velocity_mps.norm());
    }
    return v;
  }

  Esdf esdf_;
  EsdfInterpolator field_;
  ReferenceTrajectory reference_;
};

TEST_F(PillarFlight, EasaSlowsDownNearThePillarAndRecoversWithoutEasaItDoesNot) {
  const Flown easa = Fly(true), plain = Fly(false);
  ASSERT_GT(easa.knots.back().position_m.x(), 21.0);
  ASSERT_GT(plain.knots.back().position_m.x(), 21.0);
  // Far from the pillar both cruise at the speed limit.
  EXPECT_GT(MinSpeed(plain, 4.0, 20.0), 2.9);
  EXPECT_GT(MinSpeed(easa, 3.5, 5.0), 2.9);
  EXPECT_GT(MinSpeed(easa, 15.0, 20.0), 2.9);  // Recovers after the pillar.
  // Approaching the pillar EASA slows down; without it the speed stays.
  EXPECT_LT(MinSpeed(easa, 8.0, 13.0), 2.85);
  EXPECT_LT(MinSpeed(easa, 8.0, 13.0), MinSpeed(plain, 8.0, 13.0) - 0.1);
  // eta: high flying towards the pillar, low flying away from it.
  for (const auto& k : easa.knots) {
    if (k.position_m.x() > 8.0 && k.position_m.x() < 10.0) {
      EXPECT_GT(k.eta, 1.5);
    }
    if (k.position_m.x() > 14.0 && k.position_m.x() < 16.0) {
      EXPECT_LT(k.eta, 0.5);
    }
  }
}

TEST_F(PillarFlight, PlansAreCollisionFreeAndWithinTheLimits) {
  for (bool use_easa : {true, false}) {
    const Flown f = Fly(use_easa);
    for (size_t i = 0; i < f.knots.size(); ++i) {
      const MpccKnotSample& k = f.knots[i];
      EXPECT_GT(k.distance_m, 0.2) << "knot " << i;
      EXPECT_LT(k.velocity_mps.norm(), 3.0 * 1.05) << "knot " << i;
      EXPECT_LT(k.acceleration_mps2.norm(), 6.0 * 1.05) << "knot " << i;
      EXPECT_LT(k.jerk_mps3.norm(), 8.0 * 1.05) << "knot " << i;
      EXPECT_TRUE(k.position_m.allFinite());
      EXPECT_TRUE(f.solves[i].final_cost <= f.solves[i].initial_cost + 1e-9) << "solve " << i;
    }
  }
}

TEST_F(PillarFlight, SummaryReportsTheTermsAndInvalidOptionsAreRefused) {
  HighLevelMpccOptions o;
  HighLevelMpcc mpcc(field_, reference_, o);
  MpccState s;
  s.position_m = {9.0, 0.0, 1.0};
  s.velocity_mps = {3.0, 0.0, 0.0};
  s.theta_s = 4.0;
  s.theta_rate = 1.5;
  const LocalPlanSummary first = mpcc.Solve(s);
  EXPECT_FALSE(first.warm_started);
  EXPECT_GT(first.Cost("easa"), 0.0);  // Flying at the pillar within 2 m.
  double sum = 0.0;
  std::vector<std::string> names;
  for (const TermCost& c : first.costs) {
    sum += c.cost;
    names.push_back(c.name);
  }
  EXPECT_EQ(names,
            (std::vector<std::string>{"tracking", "progress", "easa", "collision", "feasibility"}));
  EXPECT_NEAR(first.final_cost, sum, 1e-9);
  EXPECT_EQ(mpcc.Horizon().size(), 41u);
  EXPECT_TRUE(mpcc.Solve(mpcc.StateAtKnot(1)).warm_started);
  o.use_easa = false;
  HighLevelMpcc plain(field_, reference_, o);
  EXPECT_EQ(plain.Solve(s).Cost("easa"), 0.0);
  o = HighLevelMpccOptions();
  o.max_speed_mps = 0.0;
  EXPECT_THROW(HighLevelMpcc(field_, reference_, o), Error);
  o = HighLevelMpccOptions();
  o.horizon = 1;
  EXPECT_THROW(HighLevelMpcc(field_, reference_, o), Error);
}

// The released code's progress: every solve restarts theta at the nearest
// reference sample plus 0.4 s, with zero rate and acceleration, whatever the
// state's theta; and its warm start reuses the previous jerks unshifted
// (reset to 0, 0, 0 and 20 on a cold start), at most 200 evaluations.
TEST_F(PillarFlight, TheOriginalProfileRestartsThetaAtTheNearestSample) {
  HighLevelMpccOptions o;
  o.restart_theta_at_nearest_sample = true;
  o.theta_lead_s = 0.4;
  o.theta_range_weight = 100.0;
  o.progress_term = MpccProgressTerm::kLinearReward;
  o.progress_weight = 0.001;
  o.max_progress_rate = HUGE_VAL;
  o.warm_start = MpccWarmStart::kUnshiftedJerks;
  o.max_evaluations = 200;
  HighLevelMpcc mpcc(field_, reference_, o);
  MpccState s;
  s.position_m = {5.02, 0.3, 1.0};  // Nearest sample: 40 (x = 5.0), theta 2.0 s.
  s.velocity_mps = {2.0, 0.0, 0.0};
  s.theta_s = 7.0;  // Ignored.
  s.theta_rate = 1.0;
  // Cold start: the reset jerks, before any solve.
  const LocalPlanSummary first = mpcc.Solve(s);
  EXPECT_FALSE(first.warm_started);
  EXPECT_LE(first.evaluations, 201);
  const std::vector<MpccKnotSample> h = mpcc.Horizon();
  EXPECT_NEAR(h[0].theta_s, 40 * 0.05 + 0.4, 1e-12);
  EXPECT_NEAR(h[0].theta_rate, 0.0, 1e-12);
  EXPECT_NEAR(h[0].theta_acceleration, 0.0, 1e-12);
  // The range hinge keeps theta at or after its restart.
  for (const MpccKnotSample& k : h) EXPECT_GE(k.theta_s, 2.4 - 0.02);
  // Warm start: the jerks of the previous solve, unshifted, from the new
  // state (here the same state: the guess is the previous plan itself).
  const std::vector<Eigen::Vector4d> jerks = mpcc.Jerks();
  o.max_evaluations = 1;  // Only the guess is evaluated.
  HighLevelMpcc once(field_, reference_, o);
  once.Solve(s);
  const LocalPlanSummary again = mpcc.Solve(s);
  EXPECT_TRUE(again.warm_started);
  EXPECT_LE(again.final_cost, first.final_cost + 1e-9);
  // With a single evaluation the plan is the reset guess: zero jerks in x,
  // y, z and 20 on theta.
  for (const Eigen::Vector4d& j : once.Jerks()) {
    EXPECT_NEAR(j.head<3>().norm(), 0.0, 1e-9);
    EXPECT_NEAR(j[3], 20.0, 1e-9);
  }
  EXPECT_EQ(jerks.size(), 40u);
}

}  // namespace
}  // namespace eva
