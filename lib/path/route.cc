#include "eva/path/route.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "eva/common/error.h"

namespace eva {
namespace {

double SegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

// Distances to a polyline through a uniform hash grid of its segments: each
// segment is listed in every cell its bounding box touches, and a query
// searches rings of cells around its own until no nearer segment can lie
// outside the rings searched.
class PolylineDistance {
 public:
  static constexpr int kMaxRing = 8;  // Farther: a search over every segment.
  PolylineDistance(const std::vector<Eigen::Vector3d>& path, double cell_m)
      : path_(path), cell_(cell_m) {
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const Eigen::Vector3i lo = CellOf(path[i].cwiseMin(path[i + 1]));
      const Eigen::Vector3i hi = CellOf(path[i].cwiseMax(path[i + 1]));
      for (int x = lo.x(); x <= hi.x(); ++x)
        for (int y = lo.y(); y <= hi.y(); ++y)
          for (int z = lo.z(); z <= hi.z(); ++z) cells_[Key({x, y, z})].push_back(i);
    }
  }

  double To(const Eigen::Vector3d& p) const {
    const Eigen::Vector3i c = CellOf(p);
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r <= kMaxRing; ++r) {
      // Every point outside the cube of rings 0 .. r - 1 lies at least r - 1
      // cells away.
      if (r > 0 && best <= (r - 1) * cell_) return best;
      for (int x = -r; x <= r; ++x)
        for (int y = -r; y <= r; ++y) {
          const bool side = std::max(std::abs(x), std::abs(y)) == r;
          for (int z = -r; z <= r; z += side ? 1 : std::max(1, 2 * r)) {
            const auto it = cells_.find(Key(c + Eigen::Vector3i(x, y, z)));
            if (it == cells_.end()) continue;
            for (size_t i : it->second) {
              best = std::min(best, SegmentDistance(p, path_[i], path_[i + 1]));
            }
          }
        }
    }
    if (best <= kMaxRing * cell_) return best;
    // Far from the path: every segment.
    for (size_t i = 0; i + 1 < path_.size(); ++i) {
      best = std::min(best, SegmentDistance(p, path_[i], path_[i + 1]));
    }
    return path_.size() == 1 ? (p - path_[0]).norm() : best;
  }

 private:
  Eigen::Vector3i CellOf(const Eigen::Vector3d& p) const {
    return (p / cell_).array().floor().cast<int>();
  }
  static int64_t Key(const Eigen::Vector3i& c) {
    return (static_cast<int64_t>(c.x()) & 0x1FFFFF) |
           ((static_cast<int64_t>(c.y()) & 0x1FFFFF) << 21) |
           ((static_cast<int64_t>(c.z()) & 0x1FFFFF) << 42);
  }

  const std::vector<Eigen::Vector3d>& path_;
  double cell_;
  std::unordered_map<int64_t, std::vector<size_t>> cells_;
};

}  // namespace

Route::Route(const std::vector<Eigen::Vector3d>& points_m, double min_spacing_m) {
  if (!(min_spacing_m > 0.0) || !std::isfinite(min_spacing_m)) {
    throw Error("route: the point spacing must be a positive number of metres");
  }
  input_arc_.reserve(points_m.size());
  for (size_t i = 0; i < points_m.size(); ++i) {
    const Eigen::Vector3d& p = points_m[i];
    if (!p.allFinite()) throw Error("route: point " + std::to_string(i + 1) + " is not finite");
    if (points_.empty()) {
      points_.push_back(p);
      arc_.push_back(0.0);
    } else if ((p - points_.back()).norm() >= min_spacing_m) {
      arc_.push_back(arc_.back() + (p - points_.back()).norm());
      points_.push_back(p);
    }
    // A merged point lies within min_spacing_m of the last kept one.
    input_arc_.push_back(arc_.back());
  }
  if (points_.size() < 2) {
    throw Error("route: fewer than two distinct points (" + std::to_string(points_m.size()) +
                " given); a route needs a start and an end");
  }
}

size_t Route::SegmentAt(double s_m) const {
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s_m);
  const size_t i = it == arc_.begin() ? 0 : static_cast<size_t>(it - arc_.begin()) - 1;
  return std::min(i, points_.size() - 2);
}

Eigen::Vector3d Route::At(double s_m) const {
  const double s = std::clamp(s_m, 0.0, length_m());
  const size_t i = SegmentAt(s);
  const double t = (s - arc_[i]) / (arc_[i + 1] - arc_[i]);
  return points_[i] + std::clamp(t, 0.0, 1.0) * (points_[i + 1] - points_[i]);
}

double Route::Project(const Eigen::Vector3d& p_m, double from_m, double to_m) const {
  const double from = std::clamp(from_m, 0.0, length_m());
  const double to = std::clamp(to_m, from, length_m());
  double best_s = from, best = (At(from) - p_m).squaredNorm();
  for (size_t i = SegmentAt(from); i + 1 < points_.size() && arc_[i] <= to; ++i) {
    const double lo = std::max(from, arc_[i]), hi = std::min(to, arc_[i + 1]);
    if (hi < lo) continue;
    const Eigen::Vector3d d = points_[i + 1] - points_[i];
    const double length = arc_[i + 1] - arc_[i];
    // The segment's nearest point to p, clamped to the interval's part of it.
    const double t = std::clamp((p_m - points_[i]).dot(d) / d.squaredNorm(),
                                (lo - arc_[i]) / length, (hi - arc_[i]) / length);
    const double e = (points_[i] + t * d - p_m).squaredNorm();
    if (e < best) {
      best = e;
      best_s = arc_[i] + t * length;
    }
  }
  return best_s;
}

std::vector<Eigen::Vector3d> Route::Slice(double from_m, double to_m) const {
  const double from = std::clamp(from_m, 0.0, length_m());
  const double to = std::clamp(to_m, from, length_m());
  std::vector<Eigen::Vector3d> out = {At(from)};
  for (size_t i = SegmentAt(from) + 1; i < points_.size() && arc_[i] < to; ++i) {
    if (arc_[i] > from) out.push_back(points_[i]);
  }
  if (to > from) out.push_back(At(to));
  return out;
}

double FarthestDistance(const std::vector<Eigen::Vector3d>& points_m,
                        const std::vector<Eigen::Vector3d>& path_m) {
  if (path_m.empty()) return std::numeric_limits<double>::infinity();
  const PolylineDistance distance(path_m, 0.5);
  double farthest = 0.0;
  for (const Eigen::Vector3d& p : points_m) farthest = std::max(farthest, distance.To(p));
  return farthest;
}

}  // namespace eva
