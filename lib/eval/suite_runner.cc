#include "eva/eval/suite_runner.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <numeric>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "eva/common/error.h"
#include "eva/eval/mission_time_bounds.h"
#include "eva/map/esdf.h"
#include "eva/sim/flight.h"

namespace eva {
namespace {

// A world and its true ESDF, shared by the runs flown in it.
struct FlownWorld {
  SuiteWorld world;
  Esdf true_esdf;
};

// The worlds of a sweep's runs (scenario and seed), each made once with its
// true ESDF for the runs that fly it (the variants), and dropped after the
// last of them. Thread-safe: a run whose world another thread is making
// waits for it.
class FlownWorlds {
 public:
  FlownWorlds(const Suite& suite, const std::vector<SuiteRun>& runs) : worlds_(suite) {
    for (const SuiteRun& run : runs) ++slots_[Key(run)].runs_left;
  }
  std::shared_ptr<const FlownWorld> Get(const SuiteRun& run) {
    std::promise<std::shared_ptr<const FlownWorld>> promise;
    std::shared_future<std::shared_ptr<const FlownWorld>> world;
    bool make = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      Slot& slot = slots_[Key(run)];
      if (!slot.world.valid()) {
        slot.world = promise.get_future().share();
        make = true;
      }
      world = slot.world;
    }
    if (make) {
      try {
        auto made = std::make_shared<FlownWorld>();
        made->world = worlds_.Make(run);
        made->true_esdf = Esdf::Compute(made->world.map);
        promise.set_value(std::move(made));
      } catch (...) {
        promise.set_exception(std::current_exception());
      }
    }
    return world.get();
  }
  // After a run flown in its world.
  void Done(const SuiteRun& run) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = slots_.find(Key(run));
    if (it != slots_.end() && --it->second.runs_left <= 0) slots_.erase(it);
  }

 private:
  static std::pair<int, uint32_t> Key(const SuiteRun& run) { return {run.scenario, run.seed}; }
  struct Slot {
    int runs_left = 0;
    std::shared_future<std::shared_ptr<const FlownWorld>> world;
  };
  SuiteWorlds worlds_;
  std::mutex mutex_;
  std::map<std::pair<int, uint32_t>, Slot> slots_;
};

}  // namespace

std::vector<RunRecord> RunSuite(const Suite& suite, const std::vector<SuiteRun>& runs,
                                const SuiteRunnerOptions& options) {
  if (options.jobs < 1) throw Error("--jobs must be at least 1");
  FlownWorlds worlds(suite, runs);
  MissionTimeBounds bounds;
  std::vector<RunRecord> records(runs.size());
  // The runs of one world one after another, so that they share it.
  std::vector<size_t> order(runs.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return std::tie(runs[a].scenario, runs[a].seed) < std::tie(runs[b].scenario, runs[b].seed);
  });
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::exception_ptr error;
  const auto worker = [&]() {
    while (!failed) {
      const size_t position = next++;
      if (position >= runs.size()) return;
      const size_t k = order[position];
      try {
        const SuiteRun& run = runs[k];
        const std::shared_ptr<const FlownWorld> flown = worlds.Get(run);
        const SuiteWorld& world = flown->world;
        const FlightOptions flight_options = SuiteRunOptions(suite, run);
        const FlightLog log =
            Fly(world.map, flown->true_esdf, FlightMission::ToGoal(world.start_m, world.goal_m),
                flight_options);
        const MissionTimeBound bound = bounds.Get(run, world, flight_options);
        worlds.Done(run);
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
