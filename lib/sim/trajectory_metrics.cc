#include "eva/sim/trajectory_metrics.h"

#include <algorithm>

namespace eva {

TrajectoryMetrics ComputeTrajectoryMetrics(const Trajectory& trajectory,
                                           const EsdfInterpolator* field) {
  TrajectoryMetrics m;
  const auto& s = trajectory.samples;
  if (s.empty()) return m;
  m.duration_s = trajectory.duration_s();
  if (field != nullptr) m.min_clearance_m = field->Distance(s[0].position_m);
  for (size_t k = 0; k < s.size(); ++k) {
    if (trajectory.has_velocity)
      m.max_speed_mps = std::max(m.max_speed_mps, s[k].velocity_mps.norm());
    if (trajectory.has_acceleration) {
      m.max_acceleration_mps2 = std::max(m.max_acceleration_mps2, s[k].acceleration_mps2.norm());
    }
    if (field != nullptr)
      m.min_clearance_m = std::min(m.min_clearance_m, field->Distance(s[k].position_m));
    if (k == 0) continue;
    const double dt = s[k].t_s - s[k - 1].t_s;
    const double step = (s[k].position_m - s[k - 1].position_m).norm();
    m.path_length_m += step;
    if (!trajectory.has_velocity && dt > 0.0)
      m.max_speed_mps = std::max(m.max_speed_mps, step / dt);
    if (trajectory.has_acceleration && dt > 0.0) {
      m.jerk_integral += (s[k].acceleration_mps2 - s[k - 1].acceleration_mps2).squaredNorm() / dt;
    }
  }
  m.mean_speed_mps = m.duration_s > 0.0 ? m.path_length_m / m.duration_s : 0.0;
  return m;
}

}  // namespace eva
