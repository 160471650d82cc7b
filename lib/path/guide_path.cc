#include "eva/path/guide_path.h"

#include <cmath>
#include <limits>

#include "eva/common/error.h"

namespace eva {

bool SegmentIsTraversable(const Esdf& esdf, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const AStarOptions& options) {
  // Every voxel the segment passes through, each once, in order (the voxel
  // traversal of Amanatides and Woo, "A Fast Voxel Traversal Algorithm for
  // Ray Tracing", Eurographics 1987).
  const GridSpec& spec = esdf.spec();
  Eigen::Vector3i v = spec.VoxelOf(a);
  const Eigen::Vector3i last = spec.VoxelOf(b);
  if (!IsTraversable(esdf, v, options)) return false;
  const Eigen::Vector3d d = b - a;
  const Eigen::Vector3d ua = (a - spec.origin_m) / spec.resolution_m;  // In voxel units.
  Eigen::Vector3i step;
  Eigen::Vector3d t_max, t_delta;  // Along the segment, as fractions of its length.
  for (int k = 0; k < 3; ++k) {
    const double dk = d[k] / spec.resolution_m;
    step[k] = dk > 0 ? 1 : (dk < 0 ? -1 : 0);
    t_delta[k] = step[k] != 0 ? 1.0 / std::abs(dk) : std::numeric_limits<double>::infinity();
    const double boundary = step[k] > 0 ? v[k] + 1.0 : v[k];
    t_max[k] = step[k] != 0 ? (boundary - ua[k]) / dk : std::numeric_limits<double>::infinity();
  }
  // At most one step per voxel face crossed; the bound guards against rounding.
  const int max_steps = (last - v).cwiseAbs().sum() + 3;
  for (int n = 0; n < max_steps && v != last; ++n) {
    int k = 0;
    if (t_max[1] < t_max[k]) k = 1;
    if (t_max[2] < t_max[k]) k = 2;
    if (t_max[k] > 1.0) break;  // Past the end of the segment.
    v[k] += step[k];
    t_max[k] += t_delta[k];
    if (!IsTraversable(esdf, v, options)) return false;
  }
  return IsTraversable(esdf, last, options);
}

GuidePath MakeGuidePath(const Esdf& esdf, const std::vector<Eigen::Vector3i>& cells,
                        const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                        const AStarOptions& astar, const GuidePathOptions& options) {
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

  for (size_t i = 1; i < guide.vertices.size(); ++i) {
    guide.length_m += (guide.vertices[i] - guide.vertices[i - 1]).norm();
  }
  if (!options.repeat_vertices) {
    guide.points = ResamplePolyline(guide.vertices, options.spacing_m);
    return guide;
  }
  guide.points = {guide.vertices.front()};
  for (size_t i = 1; i < guide.vertices.size(); ++i) {
    const Eigen::Vector3d& a = guide.vertices[i - 1];
    const Eigen::Vector3d& b = guide.vertices[i];
    const int steps =
        std::max(1, static_cast<int>(std::lround((b - a).norm() / options.spacing_m)));
    for (int k = 1; k <= steps; ++k) guide.points.push_back(a + (b - a) * (double(k) / steps));
    guide.points.push_back(b);
  }
  return guide;
}

std::vector<Eigen::Vector3d> ResamplePolyline(const std::vector<Eigen::Vector3d>& vertices,
                                              double spacing_m) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m)) {
    throw Error("guide point spacing must be a positive number of metres");
  }
  if (vertices.empty()) throw Error("guide path: no vertices to resample");
  std::vector<double> cumulative = {0.0};
  for (size_t i = 1; i < vertices.size(); ++i) {
    cumulative.push_back(cumulative.back() + (vertices[i] - vertices[i - 1]).norm());
  }
  const double length = cumulative.back();
  std::vector<Eigen::Vector3d> points = {vertices.front()};
  if (length == 0.0) return points;  // Start and end coincide: one point.
  const int intervals = std::max(1, static_cast<int>(std::ceil(length / spacing_m - 1e-9)));
  size_t segment = 1;
  for (int k = 1; k < intervals; ++k) {
    const double s = length * k / intervals;
    while (segment + 1 < cumulative.size() && cumulative[segment] < s) ++segment;
    const double t =
        (s - cumulative[segment - 1]) / (cumulative[segment] - cumulative[segment - 1]);
    points.push_back(vertices[segment - 1] + t * (vertices[segment] - vertices[segment - 1]));
  }
  points.push_back(vertices.back());
  return points;
}

}  // namespace eva
