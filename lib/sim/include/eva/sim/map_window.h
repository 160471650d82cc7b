// The window of a sparse world that a flight (and a replan of a log) reads:
// a dense grid of the world around the vehicle, placed by FlightWindow
// (flight.h), that follows it and holds the fields the planner and the
// evaluation read there. A window that covers the whole map never moves.
//
// WindowFollowOffset: when and by how much a window moves to follow a point.
// WindowSearchGoal:   where A* heads in a window, for a goal beyond it.
// TrueFieldWindow:    the true map's ESDF in a window, moved with it.
// ComputeTrajectoryMetrics on a sparse world: the clearance read in a
//                     window that follows the trajectory.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "eva/map/esdf.h"
#include "eva/map/occupancy_grid.h"
#include "eva/map/sparse_occupancy.h"
#include "eva/sim/flight.h"
#include "eva/sim/trajectory_metrics.h"

namespace eva {

// The offset (voxels) by which `window` (on `world`'s lattice) moves to
// follow `position_m`: to FlightWindow's window around it once that lies
// options.window_shift_m or more away, or at once when it reaches a border
// of the map (so that a goal there comes inside); zero otherwise.
Eigen::Vector3i WindowFollowOffset(const SparseOccupancy& world, const GridSpec& window,
                                   const Eigen::Vector3d& position_m, const FlightOptions& options);

// The goal of an A* search from `from` in `window` of a map of `map`:
// `goal` when it lies in the window's inside (the window less a margin of
// the ESDF update radius plus 0.5 m wherever it does not reach the map's
// border), else where the straight line to it leaves the inside, moved to
// the nearest traversable voxel of `known` (the planner's field) there.
Eigen::Vector3d WindowSearchGoal(const GridSpec& map, const GridSpec& window, const Esdf& known,
                                 const Eigen::Vector3d& from, const Eigen::Vector3d& goal,
                                 const FlightOptions& options);

// The true map's ESDF over a window of `world`. A window that is the whole
// map holds the exact field (Esdf::Compute of the map); a smaller one holds
// distances up to radius_m, clamped there (Esdf::ClampTo) and kept exact
// below it as it moves (Esdf::ShiftWindow): continuous, as interpolation
// needs, where a window's far values next to exact ones would make a step.
class TrueFieldWindow {
 public:
  // Throws eva::Error when `window` is not on the world's lattice.
  TrueFieldWindow(std::shared_ptr<const SparseOccupancy> world, const GridSpec& window,
                  double radius_m);
  // Moves the window by `offset` voxels (the entering slabs read from the
  // world).
  void Shift(const Eigen::Vector3i& offset);
  const Esdf& field() const { return field_; }
  const GridSpec& spec() const { return grid_.spec(); }
  bool windowed() const { return windowed_; }

 private:
  std::shared_ptr<const SparseOccupancy> world_;
  double radius_m_;
  bool windowed_;
  OccupancyGrid grid_;
  Esdf field_;
  std::vector<float> scratch_;  // The shifts' buffer.
};

// ComputeTrajectoryMetrics (trajectory_metrics.h) with the clearance read in
// a TrueFieldWindow of `world` that follows the trajectory as a flight's
// would (FlightWindow, WindowFollowOffset with `options`, the radius
// options.sensing.esdf_update_radius_m): on a map a window covers, the
// whole map's field.
TrajectoryMetrics ComputeTrajectoryMetrics(const Trajectory& trajectory,
                                           std::shared_ptr<const SparseOccupancy> world,
                                           const FlightOptions& options);

}  // namespace eva
