#include "eva/eval/mission_time_bounds.h"

#include "eva/sim/flight_config.h"

namespace eva {
namespace {

bool SameWorld(const SuiteWorld& a, const SuiteWorld& b) {
  return a.start_m == b.start_m && a.goal_m == b.goal_m && a.map.spec() == b.map.spec() &&
         a.map.cells() == b.map.cells();
}

// The entry kept for this world and these inputs, or nullptr.
template <typename Entry>
const Entry* Find(const std::vector<Entry>& entries, int scenario, uint32_t world_seed,
                  const FlightOptions& inputs) {
  for (const Entry& e : entries) {
    if (e.scenario == scenario && e.world_seed == world_seed &&
        DifferingFlightConfigKeys(e.inputs, inputs).empty()) {
      return &e;
    }
  }
  return nullptr;
}

}  // namespace

MissionTimeBound MissionTimeBounds::Get(const SuiteRun& run, const SuiteWorld& world,
                                        const FlightOptions& options) {
  const FlightOptions inputs = MissionTimeBoundOptions(options);
  const FlightOptions search_inputs = MissionSearchOptions(options);
  uint32_t world_seed = run.seed;
  std::shared_ptr<const MissionSearch> search;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto first = first_worlds_.try_emplace(run.scenario, FirstWorld{run.seed, world}).first;
    if (first->second.seed != run.seed && SameWorld(first->second.world, world)) {
      world_seed = first->second.seed;
    }
    if (const Entry* e = Find(entries_, run.scenario, world_seed, inputs)) return e->bound;
    if (const SearchEntry* e = Find(searches_, run.scenario, world_seed, search_inputs)) {
      search = e->search;
    }
  }
  const Esdf esdf = MissionEsdf(world.map, inputs);
  if (!search) {
    search = std::make_shared<const MissionSearch>(
        SearchMission(esdf, world.start_m, world.goal_m, search_inputs));
    std::lock_guard<std::mutex> lock(mutex_);
    searches_.push_back({run.scenario, world_seed, search_inputs, search});
  }
  const MissionTimeBound bound =
      BoundAlongSearch(esdf, *search, world.start_m, world.goal_m, inputs);
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.push_back({run.scenario, world_seed, inputs, bound});
  ++computed_;
  return bound;
}

int MissionTimeBounds::computed() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return computed_;
}

int MissionTimeBounds::searched() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(searches_.size());
}

}  // namespace eva
