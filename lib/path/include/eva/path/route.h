// Route: a path to follow, in order, as a polyline in the world frame
// (metres): the positions of a logged flight, or a list of waypoints.
//
// Points are parameterized by arc length s in [0, length_m()]. Consecutive
// points closer than `min_spacing_m` to the last kept one are merged (a log
// at 200 Hz of a hovering vehicle is one point), so the polyline has no
// zero-length segment; input point i keeps its arc length (InputArcLength).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace eva {

class Route {
 public:
  // Throws eva::Error when the points are not finite or span less than
  // min_spacing_m (fewer than two distinct points).
  explicit Route(const std::vector<Eigen::Vector3d>& points_m, double min_spacing_m = 0.01);

  // The kept vertices, first to last.
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  double length_m() const { return arc_.back(); }
  Eigen::Vector3d front() const { return points_.front(); }
  Eigen::Vector3d back() const { return points_.back(); }

  // The point at arc length s (clamped to [0, length]).
  Eigen::Vector3d At(double s_m) const;
  // Arc length of input point i (of the points given to the constructor).
  double InputArcLength(size_t i) const { return input_arc_[i]; }

  // The arc length of the point of the route nearest to p_m among arc
  // lengths [from_m, to_m] (clamped; ties: the smallest arc length).
  double Project(const Eigen::Vector3d& p_m, double from_m, double to_m) const;

  // The polyline from arc length from_m to to_m (clamped), its end points
  // interpolated: at least one point.
  std::vector<Eigen::Vector3d> Slice(double from_m, double to_m) const;

 private:
  // Index of the segment [points_[i], points_[i + 1]] that contains s.
  size_t SegmentAt(double s_m) const;

  std::vector<Eigen::Vector3d> points_;
  std::vector<double> arc_;        // Arc length at each kept point.
  std::vector<double> input_arc_;  // Arc length at each input point.
};

// The largest distance from any of `points_m` to the polyline `path_m` (how
// well a flown path covers a route: every point lies within it). Exact, by a
// hash grid of the path's segments. Empty path: infinity; no point: 0.
double FarthestDistance(const std::vector<Eigen::Vector3d>& points_m,
                        const std::vector<Eigen::Vector3d>& path_m);

}  // namespace eva
