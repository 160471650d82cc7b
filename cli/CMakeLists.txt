add_executable(eva_cli
  main.cc
  map_options.cc
  map_gen.cc
  map_info.cc
  map_query.cc
  map_slice.cc
  plan_reference.cc
  plan_local.cc
  flight_arguments.cc
  fly.cc
  plots.cc
  compare.cc
  ablate.cc
  bench.cc
  replan.cc
  log_reading.cc
  log_command.cc
)
set_target_properties(eva_cli PROPERTIES OUTPUT_NAME eva)
target_compile_options(eva_cli PRIVATE ${EVA_WARNINGS})
target_link_libraries(eva_cli PRIVATE eva CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(eva_cli PRIVATE EVA_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
