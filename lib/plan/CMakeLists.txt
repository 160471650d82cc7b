# eva_plan: the reference, the Low-level MPC, the High-level MPCC, SDDM.
eva_add_layer(plan
  SOURCES similarity_residual.cc collision_residual.cc smoothness_residual.cc
          reference_trajectory.cc low_level_mpc.cc reference_planner.cc
          jerk_bspline.cc easa.cc mpcc_residuals.cc local_planner.cc
          high_level_mpcc.cc directional_metric.cc damped_error_bound.cc
          obstacle_distance_index.cc sddm_governor.cc mpcc_objective.cc
          mpcc_preconditioner.cc
  LAYERS common map path solve
  PRIVATE_DEPS Ceres::ceres)
