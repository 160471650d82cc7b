// RunSuite: flies the runs of a suite with `jobs` worker threads. Each run is
// independent and deterministic (its own map, planner and vehicle), so the
// results do not depend on the number of threads or their order; only the
// timing fields do. `on_done` is called once per finished run, one call at a
// time, in the order they finish (the CLI writes each run's row there, so an
// interrupted sweep can resume). The runs of one world (scenario and seed)
// are flown one after another and share its map and true ESDF, made once;
// the records keep the order of `runs`. An eva::Error in a run stops the
// sweep and is rethrown after the running flights end.
#pragma once

#include <functional>
#include <vector>

#include "eva/eval/run_record.h"
#include "eva/eval/suite.h"

namespace eva {

struct SuiteRunnerOptions {
  int jobs = 1;
  // With the flight's whole log (the CLI keeps the flown trajectories there).
  std::function<void(const RunRecord&, const FlightLog&)> on_done;
};

std::vector<RunRecord> RunSuite(const Suite& suite, const std::vector<SuiteRun>& runs,
                                const SuiteRunnerOptions& options);

}  // namespace eva
