// The planner registry: the built-in planners and profiles by name, a planner
// of the test's own flown through the same loop, and the options a
// configuration overrides over a profile.
#include "eva/sim/planner_registry.h"

#include <gtest/gtest.h>

#include "eva/common/error.h"
#include "eva/map/map_generators.h"
#include "eva/sim/flight.h"
#include "eva/sim/flight_config.h"

namespace eva {
namespace {

// A planner that moves along the reference at its nominal speed, exactly.
class ReferenceFollower : public LocalPlanner {
 public:
  explicit ReferenceFollower(const ReferenceTrajectory& reference) : reference_(&reference) {}
  LocalPlanSummary Solve(const MpccState& initial) override {
    ++solves_;
    horizon_.clear();
    for (int k = 0; k <= 40; ++k) {
      MpccKnotSample knot;
      knot.t_s = 0.05 * k;
      knot.theta_s = initial.theta_s + knot.t_s;
      const ReferenceTrajectory::Point p = reference_->At(knot.theta_s);
      knot.position_m = p.position_m;
      knot.velocity_mps = p.derivative_mps;
      knot.acceleration_mps2.setZero();
      knot.jerk_mps3.setZero();
      knot.theta_rate = 1.0;
      horizon_.push_back(knot);
    }
    LocalPlanSummary s;
    s.status = LocalPlanStatus::kConverged;
    s.message = "followed";
    s.costs = {{"solves", static_cast<double>(solves_)}};
    return s;
  }
  std::vector<MpccKnotSample> Horizon() const override { return horizon_; }
  double SetReference(const ReferenceTrajectory& reference, double,
                      const Eigen::Vector3d&) override {
    reference_ = &reference;
    return 0.0;
  }
  void ResetWarmStart() override {}

 private:
  const ReferenceTrajectory* reference_;
  std::vector<MpccKnotSample> horizon_;
  int solves_ = 0;
};

TEST(PlannerRegistryTest, APlannerOfItsOwnFliesThroughTheSameLoop) {
  PlannerRegistry registry = PlannerRegistry::BuiltIn();
  registry.Add(PlannerEntry{"follower",
                            "the reference itself",
                            [](const LocalPlannerInputs& in) -> std::unique_ptr<LocalPlanner> {
                              return std::make_unique<ReferenceFollower>(in.reference);
                            },
                            {}});
  EXPECT_EQ(registry.PlannerNames(), (std::vector<std::string>{"mpcc", "sddm", "follower"}));
  MapGeneratorOptions g;
  g.density_per_m2 = 0.04;
  const GeneratedMap map = GenerateMap(MapKind::kForest, g, "f.pcd");
  FlightOptions o;
  o.planner = "follower";
  // Unknown to the built-in table, known to this one.
  EXPECT_THROW(Fly(GeneratedMapGrid(map, 0.0), map.scenario.start_m, map.scenario.goal_m, o),
               Error);
  const FlightLog flown =
      Fly(GeneratedMapGrid(map, 0.0),
          FlightMission::ToGoal(map.scenario.start_m, map.scenario.goal_m), o, &registry);
  ASSERT_EQ(flown.summary.outcome, FlightOutcome::kGoal) << flown.summary.message;
  // The reference's nominal 2 m/s over the 38 m (references start at rest
  // speed-wise only in the MPCC; this one jumps to 2 m/s).
  EXPECT_NEAR(flown.summary.mean_speed_mps, 2.0, 0.1);
  ASSERT_FALSE(flown.plans.empty());
  EXPECT_EQ(flown.plans.back().summary.message, "followed");
  EXPECT_EQ(flown.plans.back().summary.Cost("solves"), static_cast<double>(flown.plans.size()));
  EXPECT_EQ(flown.summary.mpcc_failures, 0);
}

TEST(PlannerRegistryTest, UnknownNamesListTheKnownOnes) {
  const PlannerRegistry r = PlannerRegistry::BuiltIn();
  const auto message = [&](auto call) {
    try {
      call();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message([&] { r.Planner("rrt"); }), "unknown planner 'rrt' (mpcc, sddm)");
  EXPECT_EQ(message([&] { r.Profile("fast"); }), "unknown profile 'fast' (default, original)");
  FlightOptions o;
  o.profile = "fast";
  std::string error;
  EXPECT_FALSE(r.Check(o, &error));
  EXPECT_NE(error.find("unknown profile 'fast'"), std::string::npos);
}

TEST(PlannerRegistryTest, ExplicitOptionsOverrideTheProfileAndAreListed) {
  const FlightOptions original = ProfileOptions("original");
  EXPECT_EQ(original.profile, "original");
  EXPECT_TRUE(OverriddenProfileOptions(original).empty());
  // What the profile sets, against the defaults.
  const std::vector<std::string> changed = DifferingFlightConfigKeys(FlightOptions(), original);
  for (const char* key : {"mpcc.progress_term", "mpcc.progress_weight", "mpcc.per_axis_limits",
                          "mpcc.quadratic_limits", "mpcc.warm_start", "mpcc.max_evaluations",
                          "reference.interpolation", "flight.goal_max_speed_mps"}) {
    EXPECT_NE(std::find(changed.begin(), changed.end(), key), changed.end()) << key;
  }
  // A configuration naming the profile: its other keys override the
  // profile's values, wherever the profile key stands.
  FlightOptions o;
  ApplyFlightConfigText(
      "mpcc: {use_easa: false, max_speed_mps: 2.5}\nplanner: {profile: original}\n", "c.yaml", &o);
  EXPECT_EQ(o.profile, "original");
  EXPECT_TRUE(o.mpcc.quadratic_limits);
  EXPECT_FALSE(o.mpcc.use_easa);
  EXPECT_EQ(OverriddenProfileOptions(o),
            (std::vector<std::string>{"mpcc.max_speed_mps", "mpcc.use_easa"}));
}

}  // namespace
}  // namespace eva
