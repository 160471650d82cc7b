eva_add_test(low_level_residuals_test LIBS Ceres::ceres)
eva_add_test(low_level_mpc_test)
eva_add_test(jerk_bspline_test)
eva_add_test(easa_test)
eva_add_test(mpcc_preconditioner_test)
eva_add_test(mpcc_objective_test)
eva_add_test(mpcc_residuals_test LIBS Ceres::ceres)
eva_add_test(sddm_test)
eva_add_test(high_level_mpcc_test)
eva_add_test(mpcc_minimizer_test LABEL slow)
# The paper's formulation solved with NLopt, as the reference for eva's MPCC
# (its test here, and tests/bench/mpcc_bench).
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
add_library(condensed_mpcc_reference STATIC condensed_mpcc_reference.cc)
target_include_directories(condensed_mpcc_reference PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                                                    PRIVATE ${PROJECT_SOURCE_DIR}/lib/plan)
target_compile_options(condensed_mpcc_reference PRIVATE ${EVA_WARNINGS})
target_link_libraries(condensed_mpcc_reference PUBLIC eva_plan PRIVATE PkgConfig::NLOPT Ceres::ceres)
eva_add_test(condensed_mpcc_reference_test LIBS condensed_mpcc_reference)
