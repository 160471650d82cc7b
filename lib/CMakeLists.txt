# One static library per layer of the pipeline. A layer links only the layers
# below it, so a call that crosses a layer upwards fails to link, and
# scripts/check_layers.py (ctest: layers.*) fails on an include that does.
#   eva_common  errors, files, text and YAML fields, statistics
#   eva_map     grids, the ESDF and its interpolation, map files, worlds
#   eva_path    A*, guide paths, routes
#   eva_plan    the reference, the Low-level MPC, the High-level MPCC, SDDM
#   eva_log     trajectories and the log formats
#   eva_sim     vehicles, sensing, the receding-horizon flight, planners, its
#               summary as JSON
#   eva_eval    comparisons, suites, benchmarks
# Layer names and their order are also in scripts/check_layers.py.
function(eva_add_layer layer)
  cmake_parse_arguments(ARG "" "" "SOURCES;LAYERS;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(eva_${layer} STATIC ${ARG_SOURCES})
  target_include_directories(eva_${layer} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(eva_${layer} PRIVATE ${EVA_WARNINGS})
  list(TRANSFORM ARG_LAYERS PREPEND eva_)
  target_link_libraries(eva_${layer} PUBLIC ${ARG_LAYERS} ${ARG_PUBLIC_DEPS}
                                     PRIVATE ${ARG_PRIVATE_DEPS})
endfunction()

eva_add_layer(common
  SOURCES common/atomic_file.cc common/rgb_image.cc common/statistics.cc common/text_fields.cc
          common/yaml_fields.cc
  PUBLIC_DEPS Eigen3::Eigen yaml-cpp
  PRIVATE_DEPS PNG::PNG)

eva_add_layer(map
  SOURCES map/grid_spec.cc map/occupancy_grid.cc map/obstacle_geometry.cc
          map/triangle_box_overlap.cc map/distance_transform.cc map/esdf.cc
          map/esdf_interpolator.cc map/map_loader.cc map/pcd_io.cc map/mesh_loader.cc
          map/octomap_loader.cc map/scenario.cc map/map_generators.cc map/esdf_slice_image.cc
          map/polyline_clearance.cc
  LAYERS common
  PRIVATE_DEPS PkgConfig::PCL_IO PkgConfig::OCTOMAP PkgConfig::ASSIMP)
# The field's square roots (of non-negative squared distances) vectorize
# without errno; IEEE square roots are correctly rounded either way.
set_source_files_properties(map/esdf.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)

eva_add_layer(path
  SOURCES path/astar.cc path/guide_path.cc path/route.cc path/route_guide.cc
  LAYERS common map)

eva_add_layer(plan
  SOURCES plan/similarity_residual.cc plan/collision_residual.cc plan/smoothness_residual.cc
          plan/reference_trajectory.cc plan/low_level_mpc.cc plan/reference_planner.cc
          plan/jerk_bspline.cc plan/easa.cc plan/mpcc_residuals.cc plan/local_planner.cc
          plan/high_level_mpcc.cc plan/directional_metric.cc plan/damped_error_bound.cc
          plan/obstacle_distance_index.cc plan/sddm_governor.cc plan/mpcc_objective.cc
          plan/mpcc_preconditioner.cc plan/lbfgs_minimizer.cc plan/sparse_levenberg_marquardt.cc
          plan/simplicial_ldlt.cc
  LAYERS common map path
  PRIVATE_DEPS Ceres::ceres)

eva_add_layer(log
  SOURCES log/trajectory.cc log/trajectory_differentiator.cc log/row_validator.cc
          log/text_rows.cc log/csv_dialect.cc log/tum_format.cc log/euroc_format.cc log/eva_csv_format.cc
          log/rosbag_format.cc log/rosbag_file.cc log/temporary_file.cc log/mapped_file.cc log/zstd_decompression.cc log/pose_messages.cc log/cdr.cc log/mcap.cc log/mcap_format.cc log/motive_format.cc log/rostopic_csv_format.cc
          log/ros2_bag.cc log/ulog.cc log/ulog_format.cc log/px4_frames.cc log/log_format_table.cc
          log/trajectory_io.cc log/log_info_json.cc
  LAYERS common
  PUBLIC_DEPS nlohmann_json::nlohmann_json
  PRIVATE_DEPS eva_rosbag SQLite::SQLite3 PkgConfig::LZ4 PkgConfig::ZSTD ZLIB::ZLIB)

eva_add_layer(sim
  SOURCES sim/ideal_vehicle.cc sim/quadrotor_vehicle.cc sim/sensing.cc sim/trajectory_metrics.cc
          sim/flight.cc sim/flight_config.cc sim/planner_registry.cc sim/original_profile.cc
          sim/flight_summary_json.cc
  LAYERS common map path plan log
  PUBLIC_DEPS nlohmann_json::nlohmann_json)

eva_add_layer(eval
  SOURCES eval/flight_time_bound.cc eval/trajectory_association.cc
          eval/trajectory_alignment.cc eval/trajectory_comparison.cc eval/suite.cc
          eval/run_record.cc eval/suite_runner.cc eval/suite_table.cc eval/suite_results.cc eval/ompl_benchmark_db.cc
          eval/bench_baseline.cc eval/open_loop_replan.cc eval/mission_time_bounds.cc
  LAYERS common map path plan log sim
  PRIVATE_DEPS SQLite::SQLite3 Threads::Threads)

# The whole library, for the CLI, the tests and the benchmarks.
add_library(eva INTERFACE)
target_link_libraries(eva INTERFACE eva_eval)
