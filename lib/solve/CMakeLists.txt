# eva_solve: the numerics below the planner: sparse Levenberg-Marquardt, its LDLT, L-BFGS.
eva_add_layer(solve
  SOURCES sparse_levenberg_marquardt.cc simplicial_ldlt.cc lbfgs_minimizer.cc
  LAYERS common
  PUBLIC_DEPS Eigen3::Eigen Ceres::ceres)
