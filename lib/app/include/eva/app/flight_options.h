// The planner options of a use case, composed in the one order the CLI and
// Python share: the profile's options, the map's inflation as the planner's,
// the configuration file, then the caller's overrides (the CLI's switches,
// Python's keyword arguments), then the check.
#pragma once

#include <string>

#include "eva/sim/flight.h"

namespace eva {

// The profile's options (`profile`; empty: the configuration file's, else
// "default"; planner_registry.h) with sensing.inflation_radius_m set to
// `inflation_radius_m`, then the configuration file `config_path` (empty:
// none; flight_config.h). Throws eva::Error for an unknown profile or a bad
// file.
FlightOptions ProfileAndConfigOptions(const std::string& profile, const std::string& config_path,
                                      double inflation_radius_m);

// Throws eva::Error naming the option when `options` are invalid, or name a
// planner or profile the built-in registry does not have.
void CheckFlightOptions(const FlightOptions& options);

}  // namespace eva
