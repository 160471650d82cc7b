# eva_map: grids, the ESDF and its interpolation, map files, worlds.
eva_add_layer(map
  SOURCES grid_spec.cc occupancy_grid.cc obstacle_geometry.cc
          triangle_box_overlap.cc distance_transform.cc esdf.cc
          esdf_interpolator.cc map_loader.cc pcd_io.cc mesh_loader.cc
          octomap_loader.cc scenario.cc map_generators.cc esdf_slice_image.cc
          polyline_clearance.cc sparse_occupancy.cc
  LAYERS common
  PRIVATE_DEPS PkgConfig::PCL_IO PkgConfig::OCTOMAP PkgConfig::ASSIMP)
# The field's square roots (of non-negative squared distances) vectorize
# without errno; IEEE square roots are correctly rounded either way.
set_source_files_properties(esdf.cc PROPERTIES COMPILE_OPTIONS -fno-math-errno)
