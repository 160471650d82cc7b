// The weighted sum of squared residuals of a subset of a Ceres problem's
// residual blocks (one term of an objective), in the paper's units: sum r^2,
// not Ceres' 1/2 sum r^2. Internal to the planning layer.
#pragma once

#include <ceres/problem.h>

#include <vector>

namespace eva::internal {

inline double TermCost(ceres::Problem* problem, const std::vector<ceres::ResidualBlockId>& blocks) {
  if (blocks.empty()) return 0.0;
  ceres::Problem::EvaluateOptions o;
  o.residual_blocks = blocks;
  double half_sum = 0.0;
  problem->Evaluate(o, &half_sum, nullptr, nullptr, nullptr);
  return 2.0 * half_sum;
}

}  // namespace eva::internal
