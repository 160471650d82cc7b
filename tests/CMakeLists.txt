find_package(GTest REQUIRED)
include(GoogleTest)

# Tests read data shipped with the project (maps/) and run the real binary.
set(EVA_TEST_DEFINITIONS
  EVA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  EVA_BINARY="$<TARGET_FILE:eva_cli>")

# The tests of each layer are in tests/LAYER/ and link only that layer (and,
# through it, the layers below); they also see its internal headers
# (lib/LAYER/), to test them. tests/cli/ runs the eva binary and links the
# whole library; tests/support/ holds the helpers they share.
#
# Test tiers, as ctest labels (scripts/test.sh --quick runs unit and
# integration): unit (the library's own tests, seconds), integration (the
# eva binary end to end, whole flights), slow (the benchmarks' suites and the
# minimizers' comparison, tens of seconds each); cluster and python are
# their own. eva_add_test(NAME [LABEL tier] [LIBS library...]) in
# tests/LAYER/CMakeLists.txt: unit unless told, integration for the cli_*
# tests.
function(eva_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "LIBS" ${ARGN})
  get_filename_component(layer ${CMAKE_CURRENT_SOURCE_DIR} NAME)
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
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
                                             ${CMAKE_CURRENT_SOURCE_DIR})
  if(layer STREQUAL "cli")
    target_link_libraries(${name} PRIVATE eva)
    add_dependencies(${name} eva_cli)
  else()
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/lib/${layer})
    target_link_libraries(${name} PRIVATE eva_${layer})
  endif()
  target_link_libraries(${name} PRIVATE GTest::gtest_main ${ARG_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${timeout_${ARG_LABEL}}
                                                                LABELS ${ARG_LABEL})
endfunction()

foreach(dir common map path solve plan log sim eval app cli)
  add_subdirectory(${dir})
endforeach()

# The plotting scripts' choice of the top view's plane (Debian's python3-numpy).
add_test(NAME plot_axes_test COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/plot_axes_test.py)
set_tests_properties(plot_axes_test PROPERTIES LABELS unit)

if(EVA_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# Layers: a program of the map layer that includes a header of the sim layer
# must fail to compile against eva_map (its include roots are map's and
# those below), and compiles and links against eva_sim.
foreach(layer map sim)
  add_executable(upward_call_${layer} EXCLUDE_FROM_ALL layers/upward_call.cc)
  target_link_libraries(upward_call_${layer} PRIVATE eva_${layer})
endforeach()
add_test(NAME layers.upward_call_fails_to_compile
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target upward_call_map)
set_tests_properties(layers.upward_call_fails_to_compile PROPERTIES
  PASS_REGULAR_EXPRESSION "eva/sim/flight.h: No such file or directory")
add_test(NAME layers.upward_call_links_with_its_layer
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target upward_call_sim)
set_tests_properties(layers.upward_call_fails_to_compile layers.upward_call_links_with_its_layer
                     PROPERTIES LABELS unit)
