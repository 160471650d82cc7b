#include "eva/path/guide_path.h"

#include <cmath>

#include "eva/common/error.h"

namespace eva {

bool SegmentIsTraversable(const Esdf& esdf, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const AStarOptions& options) {
  const GridSpec& spec = esdf.spec();
  const double length = (b - a).norm();
  const int samples = std::max(1, static_cast<int>(std::ceil(length / (0.25 * spec.resolution_m))));
  for (int k = 0; k <= samples; ++k) {
    const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(k) / samples);
    if (!IsTraversable(esdf, spec.VoxelOf(p), options)) return false;
  }
  return true;
}

GuidePath MakeGuidePath(const Esdf& esdf, const std::vector<Eigen::Vector3i>& cells,
                        const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                        const AStarOptions& astar, const GuidePathOptions& options) {
  if (!(options.spacing_m > 0.0) || !std::isfinite(options.spacing_m)) {
    throw Error("guide point spacing must be a positive number of metres");
  }
  if (cells.empty()) throw Error("guide path: the A* path is empty");
  std::vector<Eigen::Vector3d> raw;
  raw.reserve(cells.size() + 1);
  raw.push_back(start_m);
  for (size_t i = 1; i + 1 < cells.size(); ++i) raw.push_back(esdf.spec().Centre(cells[i]));
  raw.push_back(goal_m);

  GuidePath guide;
  guide.vertices.push_back(raw.front());
  size_t anchor = 0;
  while (anchor + 1 < raw.size()) {
    // The farthest vertex visible from the anchor; the next one always is,
    // since consecutive A* voxels are neighbours.
    size_t next = anchor + 1;
    for (size_t j = anchor + 2; j < raw.size(); ++j) {
      if (!SegmentIsTraversable(esdf, raw[anchor], raw[j], astar)) break;
      next = j;
    }
    guide.vertices.push_back(raw[next]);
    anchor = next;
  }
  if (guide.vertices.size() == 2 && (guide.vertices[1] - guide.vertices[0]).norm() == 0.0) {
    guide.vertices.pop_back();
  }

  std::vector<double> cumulative = {0.0};
  for (size_t i = 1; i < guide.vertices.size(); ++i) {
    cumulative.push_back(cumulative.back() + (guide.vertices[i] - guide.vertices[i - 1]).norm());
  }
  guide.length_m = cumulative.back();
  const int intervals = std::max(1, static_cast<int>(std::ceil(guide.length_m / options.spacing_m - 1e-9)));
  guide.points.push_back(start_m);
  if (guide.length_m == 0.0) return guide;  // Start and goal coincide: one point.
  size_t segment = 1;
  for (int k = 1; k < intervals; ++k) {
    const double s = guide.length_m * k / intervals;
    while (segment + 1 < cumulative.size() && cumulative[segment] < s) ++segment;
    const double t = (s - cumulative[segment - 1]) / (cumulative[segment] - cumulative[segment - 1]);
    guide.points.push_back(guide.vertices[segment - 1] +
                           t * (guide.vertices[segment] - guide.vertices[segment - 1]));
  }
  guide.points.push_back(goal_m);
  return guide;
}

}  // namespace eva
