#include "eva/map/polyline_clearance.h"

#include <cmath>
#include <limits>

namespace eva {

PolylineClearance MinimumClearance(const EsdfInterpolator& esdf,
                                   const std::vector<Eigen::Vector3d>& polyline, double step_m) {
  PolylineClearance c;
  c.min_distance_m = std::numeric_limits<double>::infinity();
  const auto sample = [&](const Eigen::Vector3d& p) {
    const double d = esdf.Distance(p);
    if (d < c.min_distance_m) {
      c.min_distance_m = d;
      c.at_m = p;
    }
  };
  if (polyline.empty()) return c;
  sample(polyline.front());
  for (size_t i = 1; i < polyline.size(); ++i) {
    const Eigen::Vector3d& a = polyline[i - 1];
    const Eigen::Vector3d& b = polyline[i];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step_m)));
    for (int k = 1; k <= n; ++k) sample(a + (b - a) * (static_cast<double>(k) / n));
  }
  return c;
}

}  // namespace eva
