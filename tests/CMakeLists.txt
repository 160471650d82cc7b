find_package(GTest REQUIRED)
include(GoogleTest)

# Tests read data shipped with the project (maps/) and run the real binary.
set(EVA_TEST_DEFINITIONS
  EVA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EVA_BINARY="$<TARGET_FILE:eva_cli>")

function(eva_add_test name)
  add_executable(${name} ${name}.cc ${ARGN})
  target_compile_options(${name} PRIVATE ${EVA_WARNINGS})
  target_compile_definitions(${name} PRIVATE ${EVA_TEST_DEFINITIONS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/lib ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE eva GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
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
eva_add_test(cli_map_test)
add_dependencies(cli_map_test eva_cli)

if(EVA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
