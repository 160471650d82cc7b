// Closed-loop flight speed: simulated flight time over wall time (the
// real-time factor), on the paper's 40 x 5 m forests (38 m flights), one
// thread. Per density and configuration, over seeds 1-3: the flight time,
// the wall time with its shares (MPCC solves, sensing with the ESDF updates,
// references), and the real-time factor. The target configuration is
// density 0.16, range sensing, quadrotor vehicle.
//
//   build/tests/bench/flight_bench [seeds]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numeric>

#include "eva/map/map_generators.h"
#include "eva/sim/flight.h"

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 3;
  struct Config {
    const char* name;
    eva::VehicleKind vehicle;
    eva::SensingMode sensing;
  };
  const Config configs[] = {
      {"ideal/full", eva::VehicleKind::kIdeal, eva::SensingMode::kFull},
      {"quadrotor/range", eva::VehicleKind::kQuadrotor, eva::SensingMode::kRange}};
  std::printf("%-8s %-16s %5s %9s %9s %9s %9s %9s %8s\n", "density", "config", "goals", "flight_s",
              "wall_s", "mpcc_s", "sense_s", "ref_s", "x_real");
  for (double density : {0.04, 0.16, 0.28, 0.40}) {
    for (const Config& c : configs) {
      double flight = 0, wall = 0, mpcc = 0, sense = 0, ref = 0;
      int goals = 0;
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
        goals += s.outcome == eva::FlightOutcome::kGoal;
        flight += s.flight_time_s;
        wall += s.sim_wall_s;
        double solves = 0.0;
        for (const auto& p : log.plans) solves += p.summary.solve_ms;
        mpcc += solves / 1000.0;
        sense += s.sensing_ms / 1000.0;
        ref += s.reference_ms / 1000.0;
      }
      std::printf("%-8.2f %-16s %2d/%-2d %9.2f %9.3f %9.3f %9.3f %9.3f %8.1f\n", density, c.name,
                  goals, seeds, flight / seeds, wall / seeds, mpcc / seeds, sense / seeds,
                  ref / seeds, flight / wall);
    }
  }
  return 0;
}
