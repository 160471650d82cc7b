# eva_eval: comparisons, suites, benchmarks.
eva_add_layer(eval
  SOURCES flight_time_bound.cc trajectory_association.cc
          trajectory_alignment.cc trajectory_comparison.cc suite.cc
          run_record.cc suite_runner.cc suite_table.cc suite_results.cc ompl_benchmark_db.cc
          bench_baseline.cc open_loop_replan.cc mission_time_bounds.cc
  LAYERS common map path plan log sim
  PRIVATE_DEPS SQLite::SQLite3 Threads::Threads)
