#include "eva/plan/local_planner.h"

#include <sstream>

namespace eva {

std::string LocalPlanStatusName(LocalPlanStatus status) {
  switch (status) {
    case LocalPlanStatus::kConverged:
      return "converged";
    case LocalPlanStatus::kIterationLimit:
      return "iteration_limit";
    case LocalPlanStatus::kNoDescent:
      return "no_descent";
    case LocalPlanStatus::kFailure:
      break;
  }
  return "failure";
}

double LocalPlanSummary::Cost(const std::string& name) const {
  for (const TermCost& c : costs) {
    if (c.name == name) return c.cost;
  }
  return 0.0;
}

std::string LocalPlanSummary::BriefReport() const {
  std::ostringstream s;
  s.precision(4);
  s << iterations << " iterations" << (warm_started ? " (warm)" : " (cold)") << ", cost "
    << initial_cost << " -> " << final_cost;
  if (!costs.empty()) {
    s << " (";
    for (size_t i = 0; i < costs.size(); ++i) {
      s << (i > 0 ? ", " : "") << costs[i].name << " " << costs[i].cost;
    }
    s << ")";
  }
  s << ", " << solve_ms << " ms, " << LocalPlanStatusName(status);
  if (!message.empty()) s << " (" << message << ")";
  return s.str();
}

}  // namespace eva
