#include "eva/eval/suite_runner.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "eva/common/error.h"
#include "eva/eval/flight_time_bound.h"
#include "eva/sim/flight_config.h"

namespace eva {
namespace {

// The lower bounds computed so far, per scenario and seed (one map) and the
// options they depend on: the variants of a sweep that do not change those
// share one (an optimal A* over the whole map and a Low-level MPC each).
// Thread-safe; two threads may compute the same bound, with the same result.
class MissionTimeBounds {
 public:
  MissionTimeBound Get(const SuiteRun& run, const SuiteWorld& world, const FlightOptions& options) {
    const FlightOptions inputs = MissionTimeBoundOptions(options);
    const std::pair<int, uint32_t> map_key(run.scenario, run.seed);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& [key, bound_inputs, bound] : bounds_) {
        if (key == map_key && DifferingFlightConfigKeys(bound_inputs, inputs).empty()) return bound;
      }
    }
    const MissionTimeBound bound =
        ComputeMissionTimeBound(world.map, world.start_m, world.goal_m, inputs);
    std::lock_guard<std::mutex> lock(mutex_);
    bounds_.emplace_back(map_key, inputs, bound);
    return bound;
  }

 private:
  std::mutex mutex_;
  std::vector<std::tuple<std::pair<int, uint32_t>, FlightOptions, MissionTimeBound>> bounds_;
};

}  // namespace

std::vector<RunRecord> RunSuite(const Suite& suite, const std::vector<SuiteRun>& runs,
                                const SuiteRunnerOptions& options) {
  if (options.jobs < 1) throw Error("--jobs must be at least 1");
  SuiteWorlds worlds(suite);
  MissionTimeBounds bounds;
  std::vector<RunRecord> records(runs.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::exception_ptr error;
  const auto worker = [&]() {
    while (!failed) {
      const size_t k = next++;
      if (k >= runs.size()) return;
      try {
        const SuiteRun& run = runs[k];
        const SuiteWorld world = worlds.Make(run);
        const FlightOptions flight_options = SuiteRunOptions(suite, run);
        const FlightLog log = Fly(world.map, world.start_m, world.goal_m, flight_options);
        const MissionTimeBound bound = bounds.Get(run, world, flight_options);
        RunRecord& r = records[k];
        r.run_index = run.index;
        r.scenario = suite.scenarios[run.scenario].name;
        r.variant = suite.variants[run.variant].name;
        r.seed = run.seed;
        r.summary = log.summary;
        r.lower_bound_s = bound.ok ? bound.time_s : 0.0;
        std::lock_guard<std::mutex> lock(mutex);
        if (options.on_done) options.on_done(r, log);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  const int threads = std::min<int>(options.jobs, static_cast<int>(runs.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return records;
}

}  // namespace eva
