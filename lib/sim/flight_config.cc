#include "eva/sim/flight_config.h"

#include <cstdio>
#include <functional>
#include <map>
#include <optional>

#include "eva/common/error.h"
#include "eva/common/yaml_fields.h"
#include "eva/sim/flight_config_yaml.h"
#include "eva/sim/planner_registry.h"

namespace eva {
namespace {

using Setter = std::function<void(const std::string& path, const YAML::Node& value,
                                  const std::string& field, FlightOptions* o)>;
// The option's value as text, to compare two sets of options.
using Getter = std::function<std::string(const FlightOptions& o)>;
struct Option {
  Setter set;
  Getter get;
};

std::string Text(double v) {
  char s[32];
  std::snprintf(s, sizeof(s), "%.17g", v);
  return s;
}
std::string Text(const std::optional<double>& v) { return v ? Text(*v) : "none"; }
std::string Text(bool v) { return v ? "true" : "false"; }
std::string Text(int v) { return std::to_string(v); }
std::string Text(uint64_t v) { return std::to_string(v); }
std::string Text(const std::string& v) { return v; }

// A name the planner registry knows (it throws otherwise).
std::string KnownPlanner(const std::string& name) {
  return PlannerRegistry::BuiltIn().Planner(name).name;
}
std::string KnownProfile(const std::string& name) {
  return PlannerRegistry::BuiltIn().Profile(name).name;
}
std::string Same(const std::string& name) { return name; }

// Section -> key -> option.
const std::map<std::string, std::map<std::string, Option>>& Options() {
  using internal::ReadYamlBool;
  using internal::ReadYamlInteger;
  using internal::ReadYamlNumber;
  using internal::ReadYamlString;
#define EVA_OPTION(expr, read)                                                                     \
  Option {                                                                                         \
    [](const std::string& path, const YAML::Node& v, const std::string& field, FlightOptions* o) { \
      o->expr = read(path, v, field);                                                              \
    },                                                                                             \
        [](const FlightOptions& o) { return Text(o.expr); }                                        \
  }
#define EVA_NUMBER(expr) EVA_OPTION(expr, ReadYamlNumber)
#define EVA_INTEGER(expr) EVA_OPTION(expr, ReadYamlInteger)
#define EVA_BOOL(expr) EVA_OPTION(expr, ReadYamlBool)
  // A name: parse(name) gives the value (or throws), name(value) the name.
#define EVA_NAMED(expr, parse, name)                                                               \
  Option {                                                                                         \
    [](const std::string& path, const YAML::Node& v, const std::string& field, FlightOptions* o) { \
      try {                                                                                        \
        o->expr = parse(ReadYamlString(path, v, field));                                           \
      } catch (const Error& e) {                                                                   \
        throw Error(internal::YamlWhere(path, v, field) + ": " + e.what());                        \
      }                                                                                            \
    },                                                                                             \
        [](const FlightOptions& o) { return Text(name(o.expr)); }                                  \
  }
  static const std::map<std::string, std::map<std::string, Option>> options = {
      {"mpcc",
       {{"horizon", EVA_INTEGER(mpcc.horizon)},
        {"dt_s", EVA_NUMBER(mpcc.dt_s)},
        {"tracking_weight", EVA_NUMBER(mpcc.tracking_weight)},
        {"progress_weight", EVA_NUMBER(mpcc.progress_weight)},
        {"easa_weight", EVA_NUMBER(mpcc.easa_weight)},
        {"collision_weight", EVA_NUMBER(mpcc.collision_weight)},
        {"feasibility_weight", EVA_NUMBER(mpcc.feasibility_weight)},
        {"use_easa", EVA_BOOL(mpcc.use_easa)},
        {"easa_alpha", EVA_NUMBER(mpcc.easa_alpha)},
        {"speed_threshold_mps", EVA_NUMBER(mpcc.speed_threshold_mps)},
        {"easa_distance_m", EVA_NUMBER(mpcc.easa_distance_m)},
        {"collision_threshold_m", EVA_NUMBER(mpcc.collision_threshold_m)},
        {"max_speed_mps", EVA_NUMBER(mpcc.max_speed_mps)},
        {"max_acceleration_mps2", EVA_NUMBER(mpcc.max_acceleration_mps2)},
        {"max_jerk_mps3", EVA_NUMBER(mpcc.max_jerk_mps3)},
        {"max_progress_rate", EVA_NUMBER(mpcc.max_progress_rate)},
        {"per_axis_limits", EVA_BOOL(mpcc.per_axis_limits)},
        {"quadratic_limits", EVA_BOOL(mpcc.quadratic_limits)},
        {"progress_term",
         EVA_NAMED(mpcc.progress_term, ParseMpccProgressTerm, MpccProgressTermName)},
        {"restart_theta_at_nearest_sample", EVA_BOOL(mpcc.restart_theta_at_nearest_sample)},
        {"theta_lead_s", EVA_NUMBER(mpcc.theta_lead_s)},
        {"theta_range_weight", EVA_NUMBER(mpcc.theta_range_weight)},
        {"theta_end_margin_s", EVA_NUMBER(mpcc.theta_end_margin_s)},
        {"easa_degenerate_below", EVA_NUMBER(mpcc.easa_degenerate_below)},
        {"absolute_distance_gates", EVA_BOOL(mpcc.absolute_distance_gates)},
        {"warm_start", EVA_NAMED(mpcc.warm_start, ParseMpccWarmStart, MpccWarmStartName)},
        {"reset_theta_jerk", EVA_NUMBER(mpcc.reset_theta_jerk)},
        {"max_iterations", EVA_INTEGER(mpcc.max_iterations)},
        {"minimizer", EVA_NAMED(mpcc.minimizer, ParseMpccMinimizer, MpccMinimizerName)},
        {"max_evaluations", EVA_INTEGER(mpcc.max_evaluations)},
        {"max_time_s", EVA_NUMBER(mpcc.max_time_s)},
        {"function_tolerance", EVA_NUMBER(mpcc.function_tolerance)},
        {"stall_speed_mps", EVA_NUMBER(mpcc.stall_speed_mps)},
        {"restart_when_plan_enters_obstacle", EVA_BOOL(mpcc.restart_when_plan_enters_obstacle)}}},
      {"reference",
       {{"reference_speed_mps", EVA_NUMBER(reference.reference_speed_mps)},
        {"local_range_m", EVA_NUMBER(reference.local_range_m)},
        {"route_lateral_acceleration_mps2", EVA_NUMBER(reference.route_lateral_acceleration_mps2)},
        {"repeat_guide_vertices", EVA_BOOL(reference.repeat_guide_vertices)},
        {"reference_clearance_m", EVA_NUMBER(reference.reference_clearance_m)},
        {"collision_weight_growth", EVA_NUMBER(reference.collision_weight_growth)},
        {"max_clearance_retries", EVA_INTEGER(reference.max_clearance_retries)},
        {"astar_clearance_m", EVA_NUMBER(reference.astar.clearance_m)},
        {"heuristic_weight", EVA_NUMBER(reference.astar.heuristic_weight)},
        {"min_z_m", EVA_NUMBER(reference.astar.min_z_m)},
        {"max_z_m", EVA_NUMBER(reference.astar.max_z_m)},
        {"similarity_weight", EVA_NUMBER(reference.mpc.similarity_weight)},
        {"collision_weight", EVA_NUMBER(reference.mpc.collision_weight)},
        {"smoothness_weight", EVA_NUMBER(reference.mpc.smoothness_weight)},
        {"collision_threshold_m", EVA_NUMBER(reference.mpc.collision_threshold_m)},
        {"mpc_solver",
         EVA_NAMED(reference.mpc.solver, ParseLowLevelMpcSolver, LowLevelMpcSolverName)},
        {"interpolation",
         EVA_NAMED(reference.interpolation, ParseInterpolation, InterpolationName)}}},
      {"sensing",
       {{"mode", EVA_NAMED(sensing.mode, ParseSensingMode, SensingModeName)},
        {"range_m", EVA_NUMBER(sensing.range_m)},
        {"max_height_difference_m", EVA_NUMBER(sensing.max_height_difference_m)},
        {"front_half_space", EVA_BOOL(sensing.front_half_space)},
        {"period_s", EVA_NUMBER(sensing.period_s)},
        {"inflation_radius_m", EVA_NUMBER(sensing.inflation_radius_m)},
        {"esdf_update_radius_m", EVA_NUMBER(sensing.esdf_update_radius_m)},
        {"unknown_is_occupied", EVA_BOOL(sensing.unknown_is_occupied)},
        {"near_range_m", EVA_NUMBER(sensing.near_range_m)}}},
      {"vehicle",
       {{"kind", EVA_NAMED(vehicle, ParseVehicleKind, VehicleKindName)},
        {"mass_kg", EVA_NUMBER(quadrotor.mass_kg)},
        {"drag_coefficient_kgpm", EVA_NUMBER(quadrotor.drag_coefficient_kgpm)},
        {"thrust_time_constant_s", EVA_NUMBER(quadrotor.thrust_time_constant_s)},
        {"attitude_time_constant_s", EVA_NUMBER(quadrotor.attitude_time_constant_s)},
        {"max_thrust_to_weight", EVA_NUMBER(quadrotor.max_thrust_to_weight)},
        {"max_tilt_rad", EVA_NUMBER(quadrotor.max_tilt_rad)},
        {"position_noise_m", EVA_NUMBER(quadrotor.position_noise_m)},
        {"velocity_noise_mps", EVA_NUMBER(quadrotor.velocity_noise_mps)},
        {"seed", EVA_INTEGER(quadrotor.seed)}}},
      {"planner",
       {{"kind", EVA_NAMED(planner, KnownPlanner, Same)},
        {"profile", EVA_NAMED(profile, KnownProfile, Same)}}},
      {"sddm",
       {{"c1", EVA_NUMBER(sddm.metric.along)},
        {"c2", EVA_NUMBER(sddm.metric.across)},
        {"position_gain", EVA_NUMBER(sddm.position_gain)},
        {"damping", EVA_NUMBER(sddm.damping)},
        {"governor_gain", EVA_NUMBER(sddm.governor_gain)},
        {"gain_scale", EVA_NUMBER(sddm.gain_scale)},
        {"max_speed_mps", EVA_NUMBER(sddm.max_speed_mps)},
        {"margin_m", EVA_NUMBER(sddm.margin_m)},
        {"max_range_m", EVA_NUMBER(sddm.max_range_m)},
        {"horizon", EVA_INTEGER(sddm.horizon)},
        {"dt_s", EVA_NUMBER(sddm.dt_s)}}},
      {"flight",
       {{"control_period_s", EVA_NUMBER(control_period_s)},
        {"reference_period_s", EVA_NUMBER(reference_period_s)},
        {"body_radius_m", EVA_NUMBER(body_radius_m)},
        {"goal_tolerance_m", EVA_NUMBER(goal_tolerance_m)},
        {"goal_max_speed_mps", EVA_NUMBER(goal_max_speed_mps)},
        {"stuck_time_s", EVA_NUMBER(stuck_time_s)},
        {"stuck_progress_m", EVA_NUMBER(stuck_progress_m)},
        {"max_flight_time_s", EVA_NUMBER(max_flight_time_s)},
        {"plan_reset_error_m", EVA_NUMBER(plan_reset_error_m)},
        {"replan_when_plan_enters_obstacle", EVA_BOOL(replan_when_plan_enters_obstacle)},
        {"plan_replan_interval_s", EVA_NUMBER(plan_replan_interval_s)},
        {"max_reference_failures", EVA_INTEGER(max_reference_failures)},
        {"max_dense_voxels", EVA_INTEGER(max_dense_voxels)},
        {"window_m", EVA_NUMBER(window_m)},
        {"window_height_m", EVA_NUMBER(window_height_m)},
        {"window_shift_m", EVA_NUMBER(window_shift_m)}}},
  };
#undef EVA_NAMED
#undef EVA_NUMBER
#undef EVA_INTEGER
#undef EVA_BOOL
#undef EVA_OPTION
  return options;
}

}  // namespace

namespace internal {

void ApplyFlightConfigSections(const YAML::Node& root, const std::string& path,
                               FlightOptions* options, bool apply_profile);

void ApplyFlightConfigNode(const YAML::Node& root, const std::string& path, FlightOptions* options,
                           bool apply_profile) {
  GuardYaml(path, [&] { ApplyFlightConfigSections(root, path, options, apply_profile); });
}

void ApplyFlightConfigSections(const YAML::Node& root, const std::string& path,
                               FlightOptions* options, bool apply_profile) {
  if (!root || root.IsNull()) return;
  if (!root.IsMap()) throw Error(path + ": a planner configuration must be a YAML mapping");
  const auto& table = Options();
  // planner.profile first: the profile sets the options the other keys then
  // override, wherever it stands in the file.
  const YAML::Node planner = root["planner"];
  if (planner && planner.IsMap() && planner["profile"]) {
    FlightOptions profiled = *options;
    table.at("planner").at("profile").set(path, planner["profile"], "planner.profile", &profiled);
    if (apply_profile) {
      PlannerRegistry::BuiltIn().Profile(profiled.profile).apply(options);
      options->profile = profiled.profile;
    }
  }
  for (const auto& section : root) {
    const std::string name = section.first.as<std::string>();
    const auto it = table.find(name);
    if (it == table.end()) {
      throw Error(YamlWhere(path, section.first, name) +
                  ": unknown section (planner, mpcc, sddm, reference, sensing, vehicle, flight)");
    }
    if (!section.second.IsMap()) {
      throw Error(YamlWhere(path, section.second, name) + " must be a mapping of options");
    }
    for (const auto& entry : section.second) {
      const std::string key = entry.first.as<std::string>();
      const std::string field = name + "." + key;
      const auto option = it->second.find(key);
      if (option == it->second.end())
        throw Error(YamlWhere(path, entry.first, field) + ": unknown option");
      if (field == "planner.profile") continue;  // Applied above.
      option->second.set(path, entry.second, field, options);
    }
  }
  std::string error;
  if (!options->IsValid(&error) || !PlannerRegistry::BuiltIn().Check(*options, &error)) {
    throw Error(path + ": " + error);
  }
}

}  // namespace internal

void ApplyFlightConfigFile(const std::string& path, FlightOptions* options, bool apply_profile) {
  internal::ApplyFlightConfigNode(internal::LoadYamlFile(path), path, options, apply_profile);
}

std::string FlightConfigProfile(const std::string& path) {
  FlightOptions options;
  ApplyFlightConfigFile(path, &options);
  return options.profile;
}

void ApplyFlightConfigText(const std::string& yaml, const std::string& source,
                           FlightOptions* options) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw Error(source + ": not valid YAML: " + e.what());
  }
  internal::ApplyFlightConfigNode(root, source, options, /*apply_profile=*/true);
}

std::vector<std::string> FlightConfigKeys() {
  std::vector<std::string> keys;
  for (const auto& [section, entries] : Options()) {
    for (const auto& entry : entries) keys.push_back(section + "." + entry.first);
  }
  return keys;
}

std::vector<std::string> DifferingFlightConfigKeys(const FlightOptions& a, const FlightOptions& b) {
  std::vector<std::string> keys;
  for (const auto& [section, entries] : Options()) {
    for (const auto& [key, option] : entries) {
      if (option.get(a) != option.get(b)) keys.push_back(section + "." + key);
    }
  }
  return keys;
}

std::vector<std::string> OverriddenProfileOptions(const FlightOptions& options) {
  std::vector<std::string> keys;
  for (const std::string& key :
       DifferingFlightConfigKeys(ProfileOptions(options.profile), options)) {
    if (key != "planner.profile") keys.push_back(key);
  }
  return keys;
}

}  // namespace eva
