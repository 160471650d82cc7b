add_library(eva
  common/atomic_file.cc
  common/rgb_image.cc
  map/grid_spec.cc
  map/occupancy_grid.cc
  map/obstacle_geometry.cc
  map/triangle_box_overlap.cc
  map/distance_transform.cc
  map/esdf.cc
  map/esdf_interpolator.cc
  map/map_loader.cc
  map/pcd_io.cc
  map/mesh_loader.cc
  map/octomap_loader.cc
  map/scenario.cc
  map/map_generators.cc
  map/esdf_slice_image.cc
  path/astar.cc
  path/guide_path.cc
  plan/similarity_residual.cc
  plan/collision_residual.cc
  plan/smoothness_residual.cc
  plan/reference_trajectory.cc
  plan/low_level_mpc.cc
  plan/reference_planner.cc
  plan/jerk_bspline.cc
  plan/easa.cc
  plan/mpcc_residuals.cc
  plan/high_level_mpcc.cc
  plan/mpcc_objective.cc
  map/polyline_clearance.cc
  common/text_fields.cc
  log/trajectory.cc
  log/trajectory_differentiator.cc
  log/row_validator.cc
  log/text_rows.cc
  log/tum_format.cc
  log/euroc_format.cc
  log/eva_csv_format.cc
  log/rosbag_format.cc
  log/trajectory_io.cc
  eval/statistics.cc
  eval/trajectory_metrics.cc
  sim/ideal_vehicle.cc
  sim/quadrotor_vehicle.cc
  sim/sensing.cc
  sim/flight.cc
  sim/flight_config.cc
  common/yaml_fields.cc
)
target_include_directories(eva PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(eva PRIVATE ${EVA_WARNINGS})
target_link_libraries(eva
  PUBLIC Eigen3::Eigen
  PRIVATE Ceres::ceres yaml-cpp PNG::PNG PkgConfig::PCL_IO PkgConfig::OCTOMAP PkgConfig::ASSIMP eva_rosbag)
