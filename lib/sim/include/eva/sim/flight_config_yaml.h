// Applying a planner configuration held in a YAML node (a section of a
// suite file, for instance). See eva/sim/flight_config.h.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "eva/sim/flight.h"

namespace eva::internal {

// `apply_profile`: as ApplyFlightConfigFile's.
void ApplyFlightConfigNode(const YAML::Node& root, const std::string& path, FlightOptions* options,
                           bool apply_profile = true);

}  // namespace eva::internal
