# eva_app: the use cases (fly, replan, compare, plan a reference or a local
# plan, read a log, map info, ablate and merge, Slurm sweeps, bench) with
# their reports and result files: what the CLI and Python run.
eva_add_layer(app
  SOURCES map.cc map_info.cc points_csv.cc route_file.cc log_reading.cc flight_options.cc
          fly.cc flight_directory.cc replan.cc compare.cc plan_reference.cc plan_local.cc
          ablate.cc ablate_slurm.cc bench.cc
  LAYERS common map path solve plan log sim eval
  PUBLIC_DEPS nlohmann_json::nlohmann_json)
