#include "eva/eval/suite_runner.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "eva/common/error.h"
#include "eva/eval/mission_time_bounds.h"

namespace eva {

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
