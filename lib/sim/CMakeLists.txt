# eva_sim: vehicles, sensing, the receding-horizon flight, planners, its summary as JSON.
eva_add_layer(sim
  SOURCES ideal_vehicle.cc quadrotor_vehicle.cc sensing.cc trajectory_metrics.cc
          flight.cc flight_config.cc planner_registry.cc original_profile.cc
          flight_summary_json.cc map_window.cc
  LAYERS common map path plan log
  PUBLIC_DEPS nlohmann_json::nlohmann_json)
