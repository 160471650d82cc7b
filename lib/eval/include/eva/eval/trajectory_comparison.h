// CompareTrajectories: the error of an estimated (or planned, or re-flown)
// trajectory against a reference, after time association and alignment.
//   position error (APE, translation part): |ref_i - T est_i| per pair,
//     with its statistics (rmse, mean, median, std, min, max);
//   speed error: |v_est| - |v_ref| per pair (velocities rotated by T);
//   per-axis error: (T est_i - ref_i) per axis, with the RMSE per axis.
// Throws eva::Error when no pair matches (naming both time spans), or when the
// alignment is degenerate (trajectory_alignment.h).
#pragma once

#include <vector>

#include "eva/common/statistics.h"
#include "eva/eval/trajectory_alignment.h"
#include "eva/eval/trajectory_association.h"
#include "eva/log/trajectory.h"

namespace eva {

struct CompareOptions {
  AssociationOptions association;
  AlignmentMode alignment = AlignmentMode::kNone;
};

struct TrajectoryComparison {
  Association association;
  RigidTransform alignment;
  std::vector<Eigen::Vector3d> error_m;  // T est_i - ref_i per pair.
  std::vector<double> position_error_m;  // Its norm.
  std::vector<double> speed_error_mps;
  SampleStatistics position, speed;
  Eigen::Vector3d axis_rmse_m = Eigen::Vector3d::Zero();
  Trajectory aligned_estimate;  // The whole estimate, transformed.
};

TrajectoryComparison CompareTrajectories(const Trajectory& ref, const Trajectory& est,
                                         const CompareOptions& options);

}  // namespace eva
