// Planner and flight configuration files: YAML that overrides the defaults of
// FlightOptions, section by section, e.g.
//
//   planner:   {kind: mpcc, profile: original}  # sddm, the baseline; default
//   mpcc:      {use_easa: false, max_speed_mps: 2.0, easa_weight: 0.2}
//   sddm:      {c1: 1, c2: 4, gain_scale: 3, max_speed_mps: 3}
//   reference: {local_range_m: 10, heuristic_weight: 2}
//   sensing:   {mode: range, range_m: 5, unknown_is_occupied: false}
//   vehicle:   {kind: quadrotor, position_noise_m: 0.02, seed: 3}
//   flight:    {body_radius_m: 0.15, max_flight_time_s: 60}
//
// Keys are the option names of HighLevelMpccOptions, SddmOptions (c1 and c2
// for the metric's eigenvalues), ReferencePlannerOptions
// (plus astar_clearance_m, heuristic_weight, min_z_m, max_z_m,
// interpolation, the Low-level MPC's weights and collision_threshold_m, and
// mpc_solver: ceres|eva), SensingOptions (mode: full|range), QuadrotorOptions
// (kind: ideal|quadrotor) and FlightOptions. An unknown section or key, or a value
// of the wrong type, is an eva::Error naming the file, the key and its line.
//
// planner.profile (planner_registry.h) is applied first, wherever it stands
// in the file: the profile's values, then the file's other keys over them.
#pragma once

#include <string>

#include "eva/sim/flight.h"

namespace eva {

// Applies the file at `path` on top of *options. With apply_profile false a
// planner.profile in the file is checked but not applied (the caller chose
// the profile: a command line's --profile).
void ApplyFlightConfigFile(const std::string& path, FlightOptions* options,
                           bool apply_profile = true);
// The profile a file names, "default" when it names none.
std::string FlightConfigProfile(const std::string& path);
// The same for YAML text; `source` names it in messages.
void ApplyFlightConfigText(const std::string& yaml, const std::string& source,
                           FlightOptions* options);
// Every key a configuration can set, "section.key", for documentation and
// for the tests.
std::vector<std::string> FlightConfigKeys();
// The keys whose values differ between a and b.
std::vector<std::string> DifferingFlightConfigKeys(const FlightOptions& a, const FlightOptions& b);
// The keys whose values differ from those of options.profile: the options
// set explicitly over the profile.
std::vector<std::string> OverriddenProfileOptions(const FlightOptions& options);

}  // namespace eva
