// The local planners and the planner profiles that the replanning loop
// (flight.h) can fly, by name: one table that the CLI (--planner,
// --profile), planner configuration files (planner: {kind, profile}) and
// suites read, and that a program can extend with planners of its own.
//
// Planners (FlightOptions::planner):
//   mpcc  the paper's High-level MPCC (high_level_mpcc.h), eva's planner;
//   sddm  the SDDM reference governor (sddm_governor.h), the paper's baseline.
// Profiles (FlightOptions::profile) set options for the planners:
//   default   the paper's formulation with eva's corrections;
//   original  the authors' released code, as the notes on it describe
//             (original_profile.h).
//
// A planner is made once per flight, on its first reference, from the
// inputs below (held by reference for the flight). Values, no globals:
// BuiltIn() returns a fresh table.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "eva/map/esdf_interpolator.h"
#include "eva/map/occupancy_grid.h"
#include "eva/plan/local_planner.h"
#include "eva/plan/reference_trajectory.h"

namespace eva {

struct FlightOptions;

struct LocalPlannerInputs {
  const EsdfInterpolator& field;         // The local planner's field (sensing.h).
  const OccupancyGrid& known_map;        // The known map, inflated.
  const ReferenceTrajectory& reference;  // The first reference.
  const FlightOptions& options;
};

struct PlannerEntry {
  std::string name, description;
  std::function<std::unique_ptr<LocalPlanner>(const LocalPlannerInputs&)> make;
  // The planner's own checks of the options (empty: none); false with a
  // sentence in *error.
  std::function<bool(const FlightOptions&, std::string*)> check;
};

struct ProfileEntry {
  std::string name, description;
  // Sets the profile's values on options that hold the defaults.
  std::function<void(FlightOptions*)> apply;
};

class PlannerRegistry {
 public:
  // mpcc and sddm; default and original.
  static PlannerRegistry BuiltIn();

  // Adds an entry, or replaces the one of the same name.
  void Add(PlannerEntry planner);
  void Add(ProfileEntry profile);

  // Throw eva::Error "unknown planner 'x' (mpcc, sddm)" (or profile).
  const PlannerEntry& Planner(const std::string& name) const;
  const ProfileEntry& Profile(const std::string& name) const;
  std::vector<std::string> PlannerNames() const;
  std::vector<std::string> ProfileNames() const;

  // The options name a known planner and profile, and pass the planner's
  // checks.
  bool Check(const FlightOptions& options, std::string* error) const;

 private:
  std::vector<PlannerEntry> planners_;
  std::vector<ProfileEntry> profiles_;
};

// The defaults with profile `name` of `registry` applied (options.profile
// set to it).
FlightOptions ProfileOptions(const std::string& name,
                             const PlannerRegistry& registry = PlannerRegistry::BuiltIn());

}  // namespace eva
