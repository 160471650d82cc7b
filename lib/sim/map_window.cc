#include "eva/sim/map_window.h"

#include <cmath>

#include "eva/map/esdf_interpolator.h"
#include "eva/map/grid_shift.h"
#include "eva/path/astar.h"

namespace eva {

Eigen::Vector3i WindowFollowOffset(const SparseOccupancy& world, const GridSpec& window,
                                   const Eigen::Vector3d& position_m,
                                   const FlightOptions& options) {
  const GridSpec& map = world.spec();
  const Eigen::Vector3i wanted = world.OffsetOf(FlightWindow(map, position_m, options));
  const Eigen::Vector3i offset = wanted - world.OffsetOf(window);
  const int shift = static_cast<int>(std::lround(options.window_shift_m / window.resolution_m));
  bool follow = offset.cwiseAbs().maxCoeff() >= shift;
  for (int a = 0; a < 3; ++a) {
    const bool at_border = wanted[a] == 0 || wanted[a] + window.dims[a] == map.dims[a];
    follow = follow || (offset[a] != 0 && at_border);
  }
  return follow ? offset : Eigen::Vector3i::Zero();
}

Eigen::Vector3d WindowSearchGoal(const GridSpec& map, const GridSpec& window, const Esdf& known,
                                 const Eigen::Vector3d& from, const Eigen::Vector3d& goal,
                                 const FlightOptions& options) {
  const double margin = options.sensing.esdf_update_radius_m + 0.5;
  Eigen::Vector3d lo = window.origin_m, hi = window.MaxCorner();
  for (int a = 0; a < 3; ++a) {
    if (lo[a] > map.origin_m[a] + 1e-9) lo[a] += margin;
    if (hi[a] < map.MaxCorner()[a] - 1e-9) hi[a] -= margin;
  }
  const Eigen::Vector3d d = goal - from;
  double t = 1.0;  // The segment from -> goal, clipped to the inside.
  for (int a = 0; a < 3; ++a) {
    if (d[a] > 0.0 && from[a] + d[a] > hi[a]) t = std::min(t, (hi[a] - from[a]) / d[a]);
    if (d[a] < 0.0 && from[a] + d[a] < lo[a]) t = std::min(t, (lo[a] - from[a]) / d[a]);
  }
  if (t >= 1.0) return goal;
  const Eigen::Vector3d target = from + std::max(t, 0.0) * d;
  const auto traversable = NearestTraversable(known, target, options.reference.astar, margin);
  return traversable ? *traversable : target;
}

TrueFieldWindow::TrueFieldWindow(std::shared_ptr<const SparseOccupancy> world,
                                 const GridSpec& window, double radius_m)
    : world_(std::move(world)),
      radius_m_(radius_m),
      windowed_(window != world_->spec()),
      grid_(window) {
  world_->CopyInto(&grid_);
  field_ = Esdf::Compute(grid_);
  if (windowed_) field_.ClampTo(radius_m_);
}

void TrueFieldWindow::Shift(const Eigen::Vector3i& offset) {
  if (offset == Eigen::Vector3i::Zero()) return;
  const Eigen::Vector3i dims = grid_.spec().dims;
  grid_.Shift(offset);
  for (const auto& [lo, hi] : EnteringSlabs(dims, offset)) world_->CopyBoxInto(&grid_, lo, hi);
  field_.ShiftWindow(grid_, offset, radius_m_, nullptr, &scratch_, /*clamped=*/true);
}

TrajectoryMetrics ComputeTrajectoryMetrics(const Trajectory& trajectory,
                                           std::shared_ptr<const SparseOccupancy> world,
                                           const FlightOptions& options) {
  TrajectoryMetrics metrics = ComputeTrajectoryMetrics(trajectory);
  const auto& samples = trajectory.samples;
  if (samples.empty()) return metrics;
  const GridSpec& map = world->spec();
  TrueFieldWindow window(world, FlightWindow(map, samples.front().position_m, options),
                         options.sensing.esdf_update_radius_m);
  const EsdfInterpolator field(window.field());
  metrics.min_clearance_m = field.Distance(samples.front().position_m);
  for (const TrajectorySample& s : samples) {
    window.Shift(WindowFollowOffset(*world, window.spec(), s.position_m, options));
    metrics.min_clearance_m = std::min(metrics.min_clearance_m, field.Distance(s.position_m));
  }
  return metrics;
}

}  // namespace eva
