// Pairing the samples of two trajectories in time, before comparing them.
//
//   nearest (default): each sample of EST is paired with the REF sample
//     nearest in time, when |dt| <= max_dt_s (evo's rule; 0.01 s default);
//   interpolate: REF is interpolated linearly (positions and velocities) at
//     EST's stamps that fall inside REF's span, between REF samples at most
//     max_gap_s apart (the feature evo's users ask for most).
// A time offset can be added to EST's stamps first.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "eva/log/trajectory.h"

namespace eva {

struct AssociationOptions {
  double max_dt_s = 0.01;
  bool interpolate = false;
  double max_gap_s = 0.1;
  double est_time_offset_s = 0.0;  // Added to EST's stamps.
  bool IsValid(std::string* error) const;
};

struct Association {
  std::vector<double> t_s;  // EST's stamps (offset applied).
  std::vector<int> est_index;
  std::vector<Eigen::Vector3d> ref_position_m, ref_velocity_mps;
  int matched() const { return static_cast<int>(t_s.size()); }
  int candidates = 0;            // EST's samples.
  double max_abs_dt_s = 0.0;     // Nearest: the largest |dt| accepted.
  std::string Describe() const;  // "matched 1200 of 1500 samples ..."
};

// Throws eva::Error for invalid options.
Association AssociateTrajectories(const Trajectory& ref, const Trajectory& est,
                                  const AssociationOptions& options);

}  // namespace eva
