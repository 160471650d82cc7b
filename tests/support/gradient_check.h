// Comparing a cost function's analytic Jacobians with Ceres' numeric ones.
#pragma once

#include <ceres/gradient_checker.h>

#include <string>
#include <vector>

namespace eva::test {

// True when every Jacobian of `cost` at `blocks` matches Ridders' numeric
// differentiation to `precision` (relative); the mismatches go to *log.
// Ridders' first step is `initial_step` of each parameter: small, since the
// fields are piecewise cubic per voxel and accelerations move 2 / dt^2 times
// faster than control points.
inline bool JacobiansMatch(const ceres::CostFunction& cost, std::vector<std::vector<double>> blocks,
                           std::string* log, double precision = 1e-4, double initial_step = 1e-7) {
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = initial_step;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;
  ceres::GradientChecker checker(&cost, no_manifolds, numeric);
  std::vector<double*> pointers;
  for (auto& b : blocks) pointers.push_back(b.data());
  ceres::GradientChecker::ProbeResults results;
  const bool ok = checker.Probe(pointers.data(), precision, &results);
  *log = results.error_log;
  return ok;
}

}  // namespace eva::test
