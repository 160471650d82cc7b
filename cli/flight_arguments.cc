#include "flight_arguments.h"

#include "eva/app/flight_options.h"
#include "eva/common/error.h"
#include "eva/sim/flight_config.h"
#include "eva/sim/planner_registry.h"

namespace eva::cli {

void FlightArguments::Register(CLI::App* app) {
  app->add_option("--config", config, "Planner configuration YAML (see eva/sim/flight_config.h)");
  app->add_flag("--no-easa", no_easa, "Drop the EASA term (the ablation)");
  const PlannerRegistry registry = PlannerRegistry::BuiltIn();
  std::string planners, profiles;
  for (const auto& name : registry.PlannerNames()) {
    planners += (planners.empty() ? "" : "; ") + name + ": " + registry.Planner(name).description;
  }
  for (const auto& name : registry.ProfileNames()) {
    profiles += (profiles.empty() ? "" : "; ") + name + ": " + registry.Profile(name).description;
  }
  app->add_option("--planner", planner, "Local planner (default mpcc). " + planners);
  app->add_option(
      "--profile", profile,
      "Planner profile (default: default); options given explicitly override it. " + profiles);
  app->add_option("--sensing", sensing, "full (default) or range");
  app->add_option("--unknown", unknown,
                  "Unseen space to the local planner with range sensing: free (default, as the "
                  "original) or occupied");
  app->add_option("--vehicle", vehicle, "ideal (default) or quadrotor");
  app->add_option("--seed", seed, "Seed of the vehicle's state-estimation noise");
  app->add_option("--position-noise", position_noise_m,
                  "Quadrotor: position noise seen by the controller (m, std)");
  app->add_option("--velocity-noise", velocity_noise_mps,
                  "Quadrotor: velocity noise seen by the controller (m/s, std)");
  app->add_option("--max-time", max_flight_time_s, "Give up after this flight time (s)");
}

FlightOptions FlightArguments::ToOptions(double inflation_radius_m) const {
  FlightOptions o = ProfileAndConfigOptions(profile, config, inflation_radius_m);
  if (no_easa) o.mpcc.use_easa = false;
  if (!planner.empty()) o.planner = PlannerRegistry::BuiltIn().Planner(planner).name;
  if (!sensing.empty()) o.sensing.mode = ParseSensingMode(sensing);
  if (unknown == "occupied" || unknown == "free") {
    o.sensing.unknown_is_occupied = unknown == "occupied";
  } else if (!unknown.empty()) {
    throw Error("--unknown: '" + unknown + "' is neither free nor occupied");
  }
  if (!vehicle.empty()) o.vehicle = ParseVehicleKind(vehicle);
  if (seed) o.quadrotor.seed = *seed;
  if (position_noise_m) o.quadrotor.position_noise_m = *position_noise_m;
  if (velocity_noise_mps) o.quadrotor.velocity_noise_mps = *velocity_noise_mps;
  if (max_flight_time_s) o.max_flight_time_s = *max_flight_time_s;
  CheckFlightOptions(o);
  return o;
}

}  // namespace eva::cli
