// Applying a planner configuration held in a YAML node (a section of a
// suite file, for instance). See eva/sim/flight_config.h.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>

#include "eva/sim/flight.h"

namespace eva::internal {

void ApplyFlightConfigNode(const YAML::Node& root, const std::string& path, FlightOptions* options);

}  // namespace eva::internal
