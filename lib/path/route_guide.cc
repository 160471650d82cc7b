#include "eva/path/route_guide.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace eva {

double RouteSpacing(const Route& route, double arc_m, const RouteGuideOptions& options) {
  const double a = options.lateral_acceleration_mps2;
  if (!(a > 0.0)) return options.spacing_m;
  // The circle through the route at arc_m and half a metre around it.
  constexpr double kHalfWidthM = 0.25;
  const Eigen::Vector3d p0 = route.At(arc_m - kHalfWidthM), p1 = route.At(arc_m),
                        p2 = route.At(arc_m + kHalfWidthM);
  const double twice_area = (p1 - p0).cross(p2 - p0).norm();
  const double chords = (p1 - p0).norm() * (p2 - p1).norm() * (p2 - p0).norm();
  const double nominal_mps = options.spacing_m / options.dt_s;
  if (!(twice_area > 1e-12 * chords)) return options.spacing_m;  // Straight.
  const double radius_m = chords / (2.0 * twice_area);
  const double speed_mps =
      std::clamp(std::sqrt(a * radius_m), options.min_speed_fraction * nominal_mps, nominal_mps);
  return speed_mps * options.dt_s;
}

GuidePath MakeRouteGuide(AStarSearch* search, const Esdf& esdf, const Route& route,
                         const Eigen::Vector3d& start_m, double from_m, const AStarOptions& astar,
                         const RouteGuideOptions& options, RouteGuideSummary* summary) {
  RouteGuideSummary s;
  s.astar.status = AStarStatus::kSuccess;
  s.astar.message = "the guide follows the route";
  const double length = route.length_m();
  const double from = std::clamp(from_m, 0.0, length);
  double end = options.length_m > 0.0 ? std::min(length, from + options.length_m) : length;
  // Polyline distance d: the join from start_m to the route at `from`, then
  // the route itself, whose arc length is from + d - join.
  const Eigen::Vector3d joint = route.At(from);
  const double join_m = (joint - start_m).norm();
  const double total_m = join_m + (end - from);
  const auto arc_at = [&](double d) { return from + std::max(0.0, d - join_m); };
  const auto point_at = [&](double d) -> Eigen::Vector3d {
    if (d < join_m) return start_m + (joint - start_m) * (d / join_m);
    return route.At(arc_at(d));
  };
  // Steps of Spacing(), scaled down so that the last point is the end.
  std::vector<double> distances = {0.0};
  while (distances.back() < total_m) {
    distances.push_back(distances.back() + RouteSpacing(route, arc_at(distances.back()), options));
  }
  const double scale = distances.size() > 1 ? total_m / distances.back() : 1.0;
  std::vector<Eigen::Vector3d> points;
  std::vector<double> arcs;
  for (double& d : distances) {
    d *= scale;
    points.push_back(point_at(d));
    arcs.push_back(std::min(end, arc_at(d)));
  }
  points.front() = start_m;
  if (points.size() > 1) points.back() = route.At(end);
  const auto free = [&](const Eigen::Vector3d& p) {
    return IsTraversable(esdf, esdf.spec().VoxelOf(p), astar);
  };

  GuidePath guide;
  guide.points.reserve(points.size());
  guide.points.push_back(points.front());
  s.arc_m.push_back(arcs.front());
  for (size_t i = 1; i < points.size();) {
    if (free(points[i])) {
      s.arc_m.push_back(arcs[i]);
      guide.points.push_back(points[i++]);
      continue;
    }
    // A blocked stretch from point i on: A* from the last guide point to the
    // first free point after it, on the route beyond the crop if need be.
    size_t j = i;
    while (j < points.size() && !free(points[j])) ++j;
    const bool beyond_crop = j == points.size();
    Eigen::Vector3d to = route.back();
    double to_arc = length;
    if (!beyond_crop) {
      to = points[j];
      to_arc = arcs[j];
    } else {
      double s_m = end;
      while (s_m < length && !free(route.At(s_m))) s_m += options.spacing_m;
      end = std::min(s_m, length);
      to = route.At(end);
      to_arc = end;
    }
    const Eigen::Vector3d from_point = guide.points.back();
    std::vector<Eigen::Vector3i> cells;
    const AStarSummary repair = search->Find(from_point, to, &cells);
    s.astar.expansions += repair.expansions;
    s.astar.time_ms += repair.time_ms;
    if (!repair.ok()) {
      char where[160];
      std::snprintf(where, sizeof(where),
                    "the route is blocked from (%.2f, %.2f, %.2f) and A* cannot go around: ",
                    points[i].x(), points[i].y(), points[i].z());
      s.astar.status = repair.status;
      s.astar.message = where + repair.message;
      s.arc_m.clear();
      if (summary != nullptr) *summary = s;
      return GuidePath();
    }
    const GuidePath around = MakeGuidePath(esdf, cells, from_point, to, astar, {options.spacing_m});
    // Arc lengths across the detour: in proportion to its length.
    const double from_arc = s.arc_m.back();
    double around_m = 0.0;
    for (size_t k = 1; k < around.points.size(); ++k) {
      around_m += (around.points[k] - around.points[k - 1]).norm();
      s.arc_m.push_back(
          from_arc + (to_arc - from_arc) *
                         (around.length_m > 0.0 ? std::min(1.0, around_m / around.length_m) : 1.0));
    }
    s.arc_m.back() = to_arc;
    guide.points.insert(guide.points.end(), around.points.begin() + 1, around.points.end());
    ++s.repaired_stretches;
    s.repaired_length_m += static_cast<double>(j - i + 1) * options.spacing_m;
    if (beyond_crop) break;
    i = j + 1;  // points[j] is the repair's last point.
  }
  guide.vertices = guide.points;
  for (size_t i = 1; i < guide.points.size(); ++i) {
    guide.length_m += (guide.points[i] - guide.points[i - 1]).norm();
  }
  s.end_arc_m = end;
  s.astar.path_length_m = guide.length_m;
  if (summary != nullptr) *summary = s;
  return guide;
}

}  // namespace eva
