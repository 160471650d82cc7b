#include "eva/app/flight_options.h"

#include "eva/common/error.h"
#include "eva/sim/flight_config.h"
#include "eva/sim/planner_registry.h"

namespace eva {

FlightOptions ProfileAndConfigOptions(const std::string& profile, const std::string& config_path,
                                      double inflation_radius_m) {
  const PlannerRegistry registry = PlannerRegistry::BuiltIn();
  const std::string chosen = !profile.empty()       ? registry.Profile(profile).name
                             : !config_path.empty() ? FlightConfigProfile(config_path)
                                                    : std::string("default");
  FlightOptions o = ProfileOptions(chosen, registry);
  o.sensing.inflation_radius_m = inflation_radius_m;
  if (!config_path.empty()) ApplyFlightConfigFile(config_path, &o, /*apply_profile=*/false);
  return o;
}

void CheckFlightOptions(const FlightOptions& options) {
  const PlannerRegistry registry = PlannerRegistry::BuiltIn();
  std::string error;
  if (!options.IsValid(&error) || !registry.Check(options, &error)) throw Error(error);
}

}  // namespace eva
