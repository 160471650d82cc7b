find_package(GTest REQUIRED)
include(GoogleTest)

# Tests read data shipped with the project (maps/) and run the real binary.
set(EVA_TEST_DEFINITIONS
  EVA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EVA_BINARY="$<TARGET_FILE:eva_cli>")

# Test tiers, as ctest labels (scripts/test.sh --quick runs unit and
# integration): unit (the library's own tests, seconds), integration (the
# eva binary end to end, whole flights), slow (the benchmarks' suites and the
# minimizers' comparison, tens of seconds each); cluster and python are
# their own. eva_add_test(NAME [LABEL tier]): unit unless told, integration
# for the cli_* tests.
function(eva_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "" ${ARGN})
  if(NOT ARG_LABEL)
    if(name MATCHES "^cli_")
      set(ARG_LABEL integration)
    else()
      set(ARG_LABEL unit)
    endif()
  endif()
  # A bound per tier, so that a hang fails soon: seconds.
  set(timeout_unit 120)
  set(timeout_integration 300)
  set(timeout_slow 900)
  add_executable(${name} ${name}.cc)
  target_compile_options(${name} PRIVATE ${EVA_WARNINGS})
  target_compile_definitions(${name} PRIVATE ${EVA_TEST_DEFINITIONS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/lib ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE eva GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_${ARG_LABEL}}
                                                                LABELS ${ARG_LABEL})
endfunction()

eva_add_test(grid_spec_test)
eva_add_test(esdf_test)
eva_add_test(esdf_interpolator_test)
eva_add_test(occupancy_grid_test)
eva_add_test(triangle_box_overlap_test)
eva_add_test(pcd_io_test)
target_link_libraries(pcd_io_test PRIVATE PkgConfig::PCL_IO)
eva_add_test(mesh_loader_test)
target_link_libraries(mesh_loader_test PRIVATE PkgConfig::ASSIMP)
eva_add_test(octomap_loader_test)
target_link_libraries(octomap_loader_test PRIVATE PkgConfig::OCTOMAP)
eva_add_test(map_loader_test)
eva_add_test(scenario_test)
eva_add_test(map_generators_test)
eva_add_test(esdf_slice_image_test)
eva_add_test(astar_test)
eva_add_test(guide_path_test)
eva_add_test(route_test)
eva_add_test(route_guide_test)
eva_add_test(low_level_residuals_test)
target_link_libraries(low_level_residuals_test PRIVATE Ceres::ceres)
eva_add_test(low_level_mpc_test)
eva_add_test(simplicial_ldlt_test)
eva_add_test(sparse_levenberg_marquardt_test)
target_link_libraries(sparse_levenberg_marquardt_test PRIVATE Ceres::ceres)
eva_add_test(jerk_bspline_test)
eva_add_test(easa_test)
eva_add_test(mpcc_preconditioner_test)
eva_add_test(lbfgs_minimizer_test)
eva_add_test(mpcc_objective_test)
eva_add_test(mpcc_residuals_test)
eva_add_test(sddm_test)
eva_add_test(flight_time_bound_test)
eva_add_test(high_level_mpcc_test)
eva_add_test(mpcc_minimizer_test LABEL slow)
# The paper's formulation solved with NLopt, as the reference for eva's MPCC.
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
add_library(condensed_mpcc_reference STATIC condensed_mpcc_reference.cc)
target_include_directories(condensed_mpcc_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                      PRIVATE ${PROJECT_SOURCE_DIR}/lib)
target_compile_options(condensed_mpcc_reference PRIVATE ${EVA_WARNINGS})
target_link_libraries(condensed_mpcc_reference PUBLIC eva PRIVATE PkgConfig::NLOPT Ceres::ceres)
eva_add_test(condensed_mpcc_reference_test)
target_link_libraries(condensed_mpcc_reference_test PRIVATE condensed_mpcc_reference)
target_link_libraries(mpcc_residuals_test PRIVATE Ceres::ceres)
eva_add_test(cli_map_test)
add_dependencies(cli_map_test eva_cli)
eva_add_test(cli_plan_test)
add_dependencies(cli_plan_test eva_cli)

eva_add_test(trajectory_io_test)
eva_add_test(csv_dialect_test)
eva_add_test(motive_format_test)
eva_add_test(rosbag_file_test)
target_link_libraries(rosbag_file_test PRIVATE eva_rosbag)
eva_add_test(ulog_test)
target_link_libraries(ulog_test PRIVATE SQLite::SQLite3)
eva_add_test(ros2_bag_test)
target_link_libraries(ros2_bag_test PRIVATE SQLite::SQLite3 PkgConfig::ZSTD)
eva_add_test(trajectory_differentiator_test)
eva_add_test(sensing_test)
eva_add_test(quadrotor_vehicle_test)
eva_add_test(flight_test LABEL integration)
eva_add_test(planner_registry_test)
eva_add_test(cli_fly_test)
target_link_libraries(cli_fly_test PRIVATE PkgConfig::OCTOMAP)
eva_add_test(trajectory_comparison_test)
eva_add_test(cli_compare_test)
add_dependencies(cli_compare_test eva_cli)
eva_add_test(run_record_test)
eva_add_test(cli_ablate_test)
add_dependencies(cli_ablate_test eva_cli)
target_link_libraries(cli_ablate_test PRIVATE SQLite::SQLite3)
eva_add_test(cli_paper_benchmark_test LABEL slow)
add_dependencies(cli_paper_benchmark_test eva_cli)
eva_add_test(cli_bench_test LABEL slow)
add_dependencies(cli_bench_test eva_cli)
eva_add_test(cli_replan_test)
add_dependencies(cli_replan_test eva_cli)
eva_add_test(cli_fidelity_test)
add_dependencies(cli_fidelity_test eva_cli)
eva_add_test(cli_log_test)
add_dependencies(cli_log_test eva_cli)
eva_add_test(cli_bad_input_test)
target_link_libraries(cli_bad_input_test PRIVATE SQLite::SQLite3)
add_dependencies(cli_bad_input_test eva_cli)
add_dependencies(cli_fly_test eva_cli)

# The plotting scripts' choice of the top view's plane (Debian's python3-numpy).
add_test(NAME plot_axes_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_axes_test.py)
set_tests_properties(plot_axes_test PROPERTIES LABELS unit)

if(EVA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Layers: the include check, and a program of the map layer calling the sim
# layer, which must fail to link against eva_map (and links against eva_sim).
eva_add_test(layer_check_test LABEL unit)
foreach(layer map sim)
  add_executable(upward_call_${layer} EXCLUDE_FROM_ALL layers/upward_call.cc)
  target_link_libraries(upward_call_${layer} PRIVATE eva_${layer})
endforeach()
add_test(NAME layers.upward_call_fails_to_link
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target upward_call_map)
set_tests_properties(layers.upward_call_fails_to_link PROPERTIES
  PASS_REGULAR_EXPRESSION "undefined reference to `eva::VehicleKindName")
add_test(NAME layers.upward_call_links_with_its_layer
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target upward_call_sim)
set_tests_properties(layers.upward_call_fails_to_link layers.upward_call_links_with_its_layer
                     PROPERTIES LABELS unit)

# Sweeps on a real one-node Slurm cluster (scripts/slurm/local_cluster.sh;
# needs root and Debian's slurm-wlm and munge). One process, so that one
# cluster serves all its tests.
add_executable(cluster_test cluster_test.cc)
target_compile_options(cluster_test PRIVATE ${EVA_WARNINGS})
target_compile_definitions(cluster_test PRIVATE ${EVA_TEST_DEFINITIONS})
target_include_directories(cluster_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cluster_test PRIVATE eva GTest::gtest)
add_dependencies(cluster_test eva_cli)
add_test(NAME cluster_test COMMAND cluster_test)
set_tests_properties(cluster_test PROPERTIES LABELS cluster TIMEOUT 900)
