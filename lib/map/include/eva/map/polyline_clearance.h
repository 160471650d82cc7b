// The smallest ESDF distance along a polyline, sampled at most step_m apart
// (and at every vertex), with the interpolation the field is queried with.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "eva/map/esdf_interpolator.h"

namespace eva {

struct PolylineClearance {
  double min_distance_m = 0.0;
  Eigen::Vector3d at_m = Eigen::Vector3d::Zero();  // Where the minimum is.
};

// Empty polylines give +infinity.
PolylineClearance MinimumClearance(const EsdfInterpolator& esdf,
                                   const std::vector<Eigen::Vector3d>& polyline, double step_m);

}  // namespace eva
