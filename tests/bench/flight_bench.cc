// Closed-loop flight speed: simulated flight time over wall time (the
// real-time factor), on the paper's 40 x 5 m forests (38 m flights), one
// thread. Per density and configuration, over seeds 1-3: the flight time,
// the wall time with its shares (MPCC solves, sensing with the ESDF updates,
// references), and the real-time factor. The target configuration is
// density 0.16, range sensing, quadrotor vehicle.
//
// Every configuration is flown `repeats` times (the flights are
// deterministic, only their wall time varies). The table shows the fastest
// repetition, whose shares add up, and the median real-time factor: on a
// shared machine other work only ever adds wall time (this VM's speed varied
// by 1.5x between runs minutes apart).
//
//   build/tests/bench/flight_bench [SEEDS] [DENSITY] [REPEATS]
// (SEEDS 3; DENSITY one of 0.04 0.16 0.28 0.40, or all; REPEATS 3)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "eva/map/map_generators.h"
#include "eva/sim/flight.h"

namespace {

// The sums over the seeds of one repetition.
struct Totals {
  double flight = 0, wall = 0, mpcc = 0, sense = 0, ref = 0;
  int goals = 0;
};

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 3;
  const double only_density = argc > 2 ? std::atof(argv[2]) : -1.0;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  if (seeds < 1 || repeats < 1 || (argc > 2 && !(only_density >= 0.0))) {
    std::fprintf(stderr, "usage: flight_bench [SEEDS >= 1] [DENSITY, 0: all] [REPEATS >= 1]\n");
    return 2;
  }
  struct Config {
    const char* name;
    eva::VehicleKind vehicle;
    eva::SensingMode sensing;
  };
  const Config configs[] = {
      {"ideal/full", eva::VehicleKind::kIdeal, eva::SensingMode::kFull},
      {"quadrotor/range", eva::VehicleKind::kQuadrotor, eva::SensingMode::kRange}};
  std::printf("%-8s %-16s %5s %9s %9s %9s %9s %9s %8s %10s\n", "density", "config", "goals",
              "flight_s", "wall_s", "mpcc_s", "sense_s", "ref_s", "x_real", "x_median");
  for (double density : {0.04, 0.16, 0.28, 0.40}) {
    if (only_density > 0.0 && std::abs(density - only_density) > 1e-9) continue;
    for (const Config& c : configs) {
      std::vector<Totals> runs;
      for (int r = 0; r < repeats; ++r) {
        Totals t;
        for (int seed = 1; seed <= seeds; ++seed) {
          eva::MapGeneratorOptions g;
          g.density_per_m2 = density;
          g.seed = static_cast<uint32_t>(seed);
          const eva::GeneratedMap map = eva::GenerateMap(eva::MapKind::kForest, g, "forest.pcd");
          const eva::OccupancyGrid truth = eva::GeneratedMapGrid(map, 0.0);
          eva::FlightOptions o;
          o.vehicle = c.vehicle;
          o.sensing.mode = c.sensing;
          const eva::FlightLog log = eva::Fly(truth, map.scenario.start_m, map.scenario.goal_m, o);
          const eva::FlightSummary& s = log.summary;
          t.goals += s.outcome == eva::FlightOutcome::kGoal;
          t.flight += s.flight_time_s;
          t.wall += s.sim_wall_s;
          for (const auto& p : log.plans) t.mpcc += p.summary.solve_ms / 1000.0;
          t.sense += s.sensing_ms / 1000.0;
          t.ref += s.reference_ms / 1000.0;
        }
        runs.push_back(t);
      }
      std::sort(runs.begin(), runs.end(),
                [](const Totals& a, const Totals& b) { return a.wall < b.wall; });
      const Totals& best = runs.front();
      const double median_wall = runs[runs.size() / 2].wall;
      std::printf("%-8.2f %-16s %2d/%-2d %9.2f %9.3f %9.3f %9.3f %9.3f %8.1f %10.1f\n", density,
                  c.name, best.goals, seeds, best.flight / seeds, best.wall / seeds,
                  best.mpcc / seeds, best.sense / seeds, best.ref / seeds, best.flight / best.wall,
                  best.flight / median_wall);
    }
  }
  return 0;
}
