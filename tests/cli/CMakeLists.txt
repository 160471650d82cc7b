# The eva binary end to end (each depends on eva_cli).
eva_add_test(cli_map_test)
eva_add_test(cli_plan_test)
eva_add_test(cli_fly_test LIBS PkgConfig::OCTOMAP)
eva_add_test(cli_compare_test)
eva_add_test(cli_ablate_test LIBS SQLite::SQLite3)
eva_add_test(cli_paper_benchmark_test LABEL slow)
eva_add_test(cli_bench_test LABEL slow)
eva_add_test(cli_replan_test)
eva_add_test(cli_fidelity_test)
eva_add_test(cli_log_test)
eva_add_test(cli_bad_input_test LIBS SQLite::SQLite3)

# Layers: the include check (scripts/check_layers.py).
eva_add_test(layer_check_test LABEL unit)

# Sweeps on a real one-node Slurm cluster (scripts/slurm/local_cluster.sh;
# needs root and Debian's slurm-wlm and munge). One process, so that one
# cluster serves all its tests.
add_executable(cluster_test cluster_test.cc)
target_compile_options(cluster_test PRIVATE ${EVA_WARNINGS})
target_compile_definitions(cluster_test PRIVATE ${EVA_TEST_DEFINITIONS})
target_include_directories(cluster_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(cluster_test PRIVATE eva GTest::gtest)
add_dependencies(cluster_test eva_cli)
add_test(NAME cluster_test COMMAND cluster_test)
set_tests_properties(cluster_test PROPERTIES LABELS cluster TIMEOUT 900)
