# One static library per layer of the pipeline, each in its own folder with
# its own CMakeLists.txt: lib/LAYER/include/eva/LAYER/ holds its public
# headers (the only include root it exposes), lib/LAYER/ its sources and
# internal headers (included as "name.h", seen by no other layer). A layer
# links, and so sees the headers of, only the layers below it: an include of
# a layer above, or of another layer's internal header, does not compile,
# and scripts/check_layers.py (ctest: layers.*) states the rule in words.
#   eva_common  errors, files, text and YAML fields, statistics
#   eva_map     grids, the ESDF and its interpolation, map files, worlds
#   eva_path    A*, guide paths, routes
#   eva_solve   sparse Levenberg-Marquardt, its LDLT, L-BFGS (Eigen, Ceres)
#   eva_plan    the reference, the Low-level MPC, the High-level MPCC, SDDM
#   eva_log     trajectories and the log formats
#   eva_sim     vehicles, sensing, the receding-horizon flight, planners, its
#               summary as JSON
#   eva_eval    comparisons, suites, benchmarks
#   eva_app     the use cases (fly, replan, compare, plan, read a log, map
#               info, ablate, bench) with their reports: what the CLI and
#               Python run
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

set(EVA_LAYERS common map path solve plan log sim eval app)
foreach(layer ${EVA_LAYERS})
  add_subdirectory(${layer})
endforeach()
set(EVA_LAYERS ${EVA_LAYERS} PARENT_SCOPE)

# The whole library, for the CLI, the tests and the benchmarks.
add_library(eva INTERFACE)
target_link_libraries(eva INTERFACE eva_app)
