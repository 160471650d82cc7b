// Command-line options shared by the commands that fly the planner (fly,
// replan): the planner configuration file and the switches that override it.
#pragma once

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

#include "eva/sim/flight.h"

namespace eva::cli {

struct FlightArguments {
  std::string config;  // --config P.yaml
  bool no_easa = false;
  std::string planner;  // mpcc|sddm; empty: the configuration's.
  std::string profile;  // default|original; empty: the configuration's.
  std::string sensing;  // Empty: the configuration's.
  std::string unknown;  // free|occupied; empty: the configuration's.
  std::string vehicle;
  std::optional<uint64_t> seed;
  std::optional<double> position_noise_m, velocity_noise_mps;
  std::optional<double> max_flight_time_s;

  void Register(CLI::App* app);
  // The profile's options (--profile, else the configuration's, else
  // default), then the configuration file, then the switches; the map's
  // inflation radius becomes the sensing inflation. Throws eva::Error.
  FlightOptions ToOptions(double inflation_radius_m) const;
};

}  // namespace eva::cli
