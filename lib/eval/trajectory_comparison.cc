#include "eva/eval/trajectory_comparison.h"

#include <cmath>
#include <cstdio>

#include "eva/common/error.h"

namespace eva {

TrajectoryComparison CompareTrajectories(const Trajectory& ref, const Trajectory& est,
                                         const CompareOptions& options) {
  TrajectoryComparison c;
  c.association = AssociateTrajectories(ref, est, options.association);
  const Association& a = c.association;
  if (a.matched() == 0) {
    char s[320];
    std::snprintf(s, sizeof(s),
                  "no matched time stamps: REF spans [%.3f, %.3f] s, EST [%.3f, %.3f] s "
                  "(offset %.3f s); %s",
                  ref.empty() ? 0.0 : ref.samples.front().t_s,
                  ref.empty() ? 0.0 : ref.samples.back().t_s,
                  est.empty() ? 0.0 : est.samples.front().t_s,
                  est.empty() ? 0.0 : est.samples.back().t_s, options.association.est_time_offset_s,
                  options.association.interpolate ? "check the clocks or --max-gap"
                                                  : "try a larger --max-dt or --interpolate");
    throw Error(s);
  }
  std::vector<Eigen::Vector3d> est_positions;
  for (int i : a.est_index) est_positions.push_back(est.samples[i].position_m);
  const bool orientations = ref.has_orientation && est.has_orientation;
  // The reference's first pose for origin alignment: its sample nearest the
  // first pair.
  Eigen::Quaterniond ref_first = Eigen::Quaterniond::Identity();
  if (orientations) {
    double best = 1e300;
    for (const auto& s : ref.samples) {
      if (std::abs(s.t_s - a.t_s[0]) < best) {
        best = std::abs(s.t_s - a.t_s[0]);
        ref_first = s.orientation;
      }
    }
  }
  const Eigen::Quaterniond est_first = est.samples[a.est_index[0]].orientation;
  c.alignment =
      ComputeAlignment(a.ref_position_m, est_positions, options.alignment,
                       orientations ? &ref_first : nullptr, orientations ? &est_first : nullptr);
  c.aligned_estimate = est;
  const Eigen::Quaterniond q(c.alignment.rotation);
  for (auto& s : c.aligned_estimate.samples) {
    s.position_m = c.alignment.Apply(s.position_m);
    s.velocity_mps = c.alignment.rotation * s.velocity_mps;
    s.acceleration_mps2 = c.alignment.rotation * s.acceleration_mps2;
    s.orientation = (q * s.orientation).normalized();
  }
  Eigen::Vector3d squares = Eigen::Vector3d::Zero();
  for (int k = 0; k < a.matched(); ++k) {
    const TrajectorySample& e = c.aligned_estimate.samples[a.est_index[k]];
    const Eigen::Vector3d d = e.position_m - a.ref_position_m[k];
    c.error_m.push_back(d);
    c.position_error_m.push_back(d.norm());
    squares += d.cwiseProduct(d);
    if (ref.has_velocity && est.has_velocity) {
      c.speed_error_mps.push_back(e.velocity_mps.norm() - a.ref_velocity_mps[k].norm());
    }
  }
  c.axis_rmse_m = (squares / a.matched()).cwiseSqrt();
  c.position = ComputeStatistics(c.position_error_m);
  c.speed = ComputeStatistics(c.speed_error_mps);
  return c;
}

}  // namespace eva
