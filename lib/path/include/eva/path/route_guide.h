// Guide points along a Route (route.h): the path a logged flight took, or a
// list of waypoints, as the guide of a reference instead of an A* path to a
// goal (the first layer of the paper's framework, replaced by the route).
//
// The guide starts at `start_m` (the vehicle), joins the route at arc length
// from_m (its progress along the route) and follows it for length_m of arc
// length (0: to the route's end). Its points are spacing_m apart (the
// reference speed times the step), closer where the route turns tightly:
// the reference is the model's trajectory at one point per step, so the
// spacing sets its speed, and a logged flight turns far tighter than a
// planner at its nominal speed can (V1_02: radii of 0.3 to 1 m at 1 m/s).
// With lateral_acceleration_mps2 = a above zero the reference speed is at
// most sqrt(a R), R the radius of the route's circle through the point and
// the points 0.25 m before and after it, and at least min_speed_fraction of
// the nominal speed (a route that reverses has R = 0).
// Where it enters a voxel that A* may not enter (closer to an obstacle than
// the A* clearance, or outside the height band: IsTraversable), that stretch
// only is repaired: A* from the last guide point before it to the first one
// after it (on the route beyond the crop when the stretch reaches it),
// shortened and resampled like any A* guide (MakeGuidePath). The rest of the
// guide is the route itself.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "eva/map/esdf.h"
#include "eva/path/astar.h"
#include "eva/path/guide_path.h"
#include "eva/path/route.h"

namespace eva {

struct RouteGuideOptions {
  double spacing_m = 0.1;                  // Nominal guide spacing (reference speed x step).
  double dt_s = 0.05;                      // The reference's step (s).
  double length_m = 0.0;                   // Arc length of route to follow; 0: to its end.
  double lateral_acceleration_mps2 = 0.0;  // 0: the nominal spacing everywhere.
  double min_speed_fraction = 0.25;
};

// The guide spacing at arc length arc_m of the route (see above).
double RouteSpacing(const Route& route, double arc_m, const RouteGuideOptions& options);

struct RouteGuideSummary {
  // kSuccess, or the status of the repair that failed (its message says
  // where along the route).
  AStarSummary astar;
  int repaired_stretches = 0;
  double repaired_length_m = 0.0;  // Of route replaced by A* paths.
  double end_arc_m = 0.0;          // Arc length of the route where the guide ends.
  // The route's arc length at each guide point (interpolated across the
  // repairs): how far along the route a point of the guide, or of the
  // reference smoothed from it, is.
  std::vector<double> arc_m;

  bool ok() const { return astar.ok(); }
};

// `search` runs the repairs (on the field it was made with, `esdf`). On
// failure the guide is empty and the summary says why.
GuidePath MakeRouteGuide(AStarSearch* search, const Esdf& esdf, const Route& route,
                         const Eigen::Vector3d& start_m, double from_m, const AStarOptions& astar,
                         const RouteGuideOptions& options, RouteGuideSummary* summary);

}  // namespace eva
