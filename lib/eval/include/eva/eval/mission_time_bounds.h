// MissionTimeBounds: the flight-time lower bounds of a sweep's runs, each
// computed once per world and the options it depends on
// (MissionTimeBoundOptions): an optimal A* over the whole map and a
// Low-level MPC, shared by the variants that do not change those options
// and by the seeds that do not change the world (a map file, or a generator
// that ignores the seed, flown with other vehicle noise). The A* search, the
// costly part, is shared further: by every bound of a world with the same
// MissionSearchOptions (eva's and the `original` profile's bounds differ in
// the reference, not in the search). Each kept search is a voxel path.
//
// Two runs share a world when their scenario and seed are equal, or when
// both worlds equal the scenario's first one (the same grid, voxel for
// voxel, start and goal); only that first world is kept, so the memory is
// one map per scenario. Thread-safe: two threads may compute the same bound,
// with the same result.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "eva/eval/flight_time_bound.h"
#include "eva/eval/suite.h"

namespace eva {

class MissionTimeBounds {
 public:
  // The bound of `run` flown with `options` in `world` (the run's world).
  MissionTimeBound Get(const SuiteRun& run, const SuiteWorld& world, const FlightOptions& options);
  // How many bounds were computed (the others were shared).
  int computed() const;
  // How many A* searches they took.
  int searched() const;

 private:
  struct Entry {
    int scenario;
    uint32_t world_seed;  // The seed of the run whose world it was computed on.
    FlightOptions inputs;
    MissionTimeBound bound;
  };
  struct SearchEntry {
    int scenario;
    uint32_t world_seed;
    FlightOptions inputs;  // MissionSearchOptions.
    std::shared_ptr<const MissionSearch> search;
  };
  struct FirstWorld {
    uint32_t seed;
    SuiteWorld world;
  };
  mutable std::mutex mutex_;
  std::vector<Entry> entries_;
  std::vector<SearchEntry> searches_;
  std::map<int, FirstWorld> first_worlds_;  // By scenario.
  int computed_ = 0;
};

}  // namespace eva
