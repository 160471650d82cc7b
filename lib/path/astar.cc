#include "eva/path/astar.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "eva/common/error.h"

namespace eva {
namespace {

// The exact length of the shortest 26-connected path between two voxels in
// free space, in voxel units: sqrt(3) d1 + sqrt(2) (d2 - d1) + (d3 - d2) for
// the sorted absolute offsets d1 <= d2 <= d3.
double OctileDistance(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  const int dx = std::abs(a.x() - b.x()), dy = std::abs(a.y() - b.y()),
            dz = std::abs(a.z() - b.z());
  // Sorted without a call: the smallest, the middle and the largest offset.
  const int d1 = std::min(std::min(dx, dy), dz), d3 = std::max(std::max(dx, dy), dz);
  const int d2 = dx + dy + dz - d1 - d3;
  return std::sqrt(3.0) * d1 + std::sqrt(2.0) * (d2 - d1) + (d3 - d2);
}

// A voxel's state in a search (the low two bits of its tag), and the
// number of rounds the tag's other 30 bits count.
enum State : uint32_t { kBlocked, kUnseen, kOpen, kClosed };
constexpr uint32_t kRounds = uint32_t{1} << 30;

std::string Point(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

}  // namespace

bool AStarOptions::IsValid(std::string* error) const {
  std::string e;
  if (!std::isfinite(clearance_m))
    e = "clearance must be finite";
  else if (max_expansions <= 0)
    e = "max expansions must be positive";
  else if (!(heuristic_weight >= 1.0) || !std::isfinite(heuristic_weight))
    e = "heuristic weight must be at least 1";
  else if (!(max_time_s > 0.0))
    e = "max time must be positive";
  else if (min_z_m && max_z_m && !(*max_z_m > *min_z_m))
    e = "height band is empty";
  if (e.empty()) return true;
  if (error != nullptr) *error = e;
  return false;
}

std::string AStarStatusName(AStarStatus status) {
  switch (status) {
    case AStarStatus::kSuccess:
      return "success";
    case AStarStatus::kStartOutsideMap:
      return "start_outside_map";
    case AStarStatus::kGoalOutsideMap:
      return "goal_outside_map";
    case AStarStatus::kStartBlocked:
      return "start_blocked";
    case AStarStatus::kGoalBlocked:
      return "goal_blocked";
    case AStarStatus::kNoPath:
      return "no_path";
    case AStarStatus::kExpansionLimit:
      return "expansion_limit";
    case AStarStatus::kTimeLimit:
      return "time_limit";
  }
  return "unknown";
}

bool IsTraversable(const Esdf& esdf, const Eigen::Vector3i& v, const AStarOptions& options) {
  const GridSpec& spec = esdf.spec();
  if (!spec.Contains(v)) return false;
  if (esdf.At(v) < options.clearance_m) return false;
  const double z = spec.Centre(v).z();
  if (options.min_z_m && z < *options.min_z_m) return false;
  if (options.max_z_m && z > *options.max_z_m) return false;
  return true;
}

std::optional<Eigen::Vector3d> NearestTraversable(const Esdf& esdf, const Eigen::Vector3d& p_m,
                                                  const AStarOptions& options,
                                                  double max_distance_m) {
  const GridSpec& spec = esdf.spec();
  const int r = static_cast<int>(std::ceil(max_distance_m / spec.resolution_m));
  const Eigen::Vector3i centre = spec.VoxelOf(p_m);
  std::optional<Eigen::Vector3d> best;
  double best_d2 = max_distance_m * max_distance_m;
  for (int k = -r; k <= r; ++k) {
    for (int j = -r; j <= r; ++j) {
      for (int i = -r; i <= r; ++i) {
        const Eigen::Vector3i v = centre + Eigen::Vector3i(i, j, k);
        if (!IsTraversable(esdf, v, options)) continue;
        const Eigen::Vector3d c = spec.Centre(v);
        const double d2 = (c - p_m).squaredNorm();
        if (d2 < best_d2 || (!best && d2 <= best_d2)) {
          best_d2 = d2;
          best = c;
        }
      }
    }
  }
  return best;
}

AStarSearch::AStarSearch(const Esdf& esdf, const AStarOptions& options)
    : esdf_(&esdf), options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error("A*: " + error);
  // The grid padded by one voxel on every side: the padding lies outside the
  // map, hence is blocked, so neighbour offsets need no bounds checks.
  const Eigen::Vector3i pd = esdf.spec().dims + Eigen::Vector3i::Constant(2);
  stride_y_ = pd.x();
  stride_z_ = static_cast<int64_t>(pd.x()) * pd.y();
  const int64_t n = stride_z_ * pd.z();
  tag_.assign(n, 0);
  // Read only where stamped: left uninitialized (no page is touched, let
  // alone zeroed, before a search reaches it).
  node_.reset(new Node[n]);
}

AStarSummary AStarSearch::Find(const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                               std::vector<Eigen::Vector3i>* path) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed_ms = [&] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  };
  path->clear();
  AStarSummary summary;
  const Esdf& esdf = *esdf_;
  const AStarOptions& options = options_;
  const GridSpec& spec = esdf.spec();
  const Eigen::Vector3i start = spec.VoxelOf(start_m), goal = spec.VoxelOf(goal_m);
  const auto fail = [&](AStarStatus status, const std::string& message) {
    summary.status = status;
    summary.message = message;
    summary.time_ms = elapsed_ms();
    return summary;
  };
  if (!start_m.allFinite() || !spec.Contains(start)) {
    return fail(AStarStatus::kStartOutsideMap, "start " + Point(start_m) + " lies outside the map");
  }
  if (!goal_m.allFinite() || !spec.Contains(goal)) {
    return fail(AStarStatus::kGoalOutsideMap, "goal " + Point(goal_m) + " lies outside the map");
  }
  const auto blocked_message = [&](const char* what, const Eigen::Vector3d& p,
                                   const Eigen::Vector3i& v) {
    std::ostringstream s;
    s.precision(3);
    if (esdf.At(v) >= options.clearance_m) {
      s << what << " " << Point(p) << " lies outside the height band";
    } else {
      s << what << " " << Point(p) << " is blocked: its voxel is " << esdf.At(v)
        << " m from the nearest obstacle, the clearance is " << options.clearance_m << " m";
    }
    return s.str();
  };
  if (!IsTraversable(esdf, start, options)) {
    return fail(AStarStatus::kStartBlocked, blocked_message("start", start_m, start));
  }
  if (!IsTraversable(esdf, goal, options)) {
    return fail(AStarStatus::kGoalBlocked, blocked_message("goal", goal_m, goal));
  }

  if (++round_ == kRounds) {  // Stamps wrapped around: forget them all once.
    std::fill(tag_.begin(), tag_.end(), 0);
    round_ = 1;
  }
  const int64_t sy = stride_y_, sz = stride_z_;
  const auto padded = [&](const Eigen::Vector3i& v) {
    return (v.x() + 1) + (v.y() + 1) * sy + (v.z() + 1) * sz;
  };
  const auto unpadded = [&](int64_t index) {
    const int k = static_cast<int>(index / sz);
    const int64_t rest = index - k * sz;
    return Eigen::Vector3i(static_cast<int>(rest % sy) - 1, static_cast<int>(rest / sy) - 1, k - 1);
  };
  // The state of voxel v (padded index i) in this search, classified on
  // first touch, and a change of it.
  const uint32_t stamp = round_ << 2;
  const auto state = [&](int64_t i, const Eigen::Vector3i& v) {
    if ((tag_[i] & ~3u) != stamp) {
      tag_[i] = stamp | (IsTraversable(esdf, v, options) ? kUnseen : kBlocked);
    }
    return tag_[i] & 3u;
  };
  const auto set_state = [&](int64_t i, uint32_t s) { tag_[i] = stamp | s; };
  struct Neighbour {
    int64_t offset;
    double cost;
    Eigen::Vector3i step;  // In voxels: the neighbour is the voxel + step.
  };
  Neighbour neighbours[26];
  int count = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        neighbours[count++] = {dx + dy * sy + dz * sz,
                               std::sqrt(static_cast<double>(dx * dx + dy * dy + dz * dz)),
                               Eigen::Vector3i(dx, dy, dz)};
      }

  // The open list: std::priority_queue's operations on a heap kept
  // between searches (its capacity stays).
  std::vector<OpenEntry>& open = open_;
  open.clear();
  const auto push = [&](const OpenEntry& e) {
    open.push_back(e);
    std::push_heap(open.begin(), open.end());
  };
  const int64_t start_index = padded(start), goal_index = padded(goal);
  set_state(start_index, kOpen);  // Traversable: checked above.
  node_[start_index] = {0.0, -1};
  push({options.heuristic_weight * OctileDistance(start, goal), 0.0, start_index});
  bool found = false;
  while (!open.empty()) {
    std::pop_heap(open.begin(), open.end());
    const OpenEntry top = open.back();
    open.pop_back();
    if ((tag_[top.index] & 3u) == kClosed) continue;  // Stamped when pushed.
    set_state(top.index, kClosed);
    if (top.index == goal_index) {
      found = true;
      break;
    }
    if (++summary.expansions >= options.max_expansions) {
      return fail(AStarStatus::kExpansionLimit,
                  "A* stopped after " + std::to_string(summary.expansions) + " expansions");
    }
    if ((summary.expansions & 1023) == 0 && elapsed_ms() > 1e3 * options.max_time_s) {
      return fail(AStarStatus::kTimeLimit, "A* stopped at its time limit");
    }
    const Eigen::Vector3i top_voxel = unpadded(top.index);
    for (const Neighbour& nb : neighbours) {
      const int64_t wi = top.index + nb.offset;
      const Eigen::Vector3i w = top_voxel + nb.step;
      const uint32_t ws = state(wi, w);
      if (ws == kBlocked || ws == kClosed) continue;
      const double gw = top.g + nb.cost;
      if (ws == kOpen && gw >= node_[wi].g) continue;
      set_state(wi, kOpen);
      node_[wi] = {gw, top.index};
      push({gw + options.heuristic_weight * OctileDistance(w, goal), gw, wi});
    }
  }
  if (!found) {
    std::ostringstream msg;
    msg << "no path from start " << Point(start_m) << " to goal " << Point(goal_m)
        << " keeps the clearance of " << options.clearance_m << " m";
    return fail(AStarStatus::kNoPath, msg.str());
  }
  for (int64_t i = goal_index; i >= 0; i = node_[i].parent) path->push_back(unpadded(i));
  std::reverse(path->begin(), path->end());
  for (size_t i = 1; i < path->size(); ++i) {
    summary.path_length_m +=
        ((*path)[i] - (*path)[i - 1]).cast<double>().norm() * spec.resolution_m;
  }
  summary.status = AStarStatus::kSuccess;
  summary.message = "found a path of " + std::to_string(path->size()) + " voxels";
  summary.time_ms = elapsed_ms();
  return summary;
}

AStarSummary FindPath(const Esdf& esdf, const Eigen::Vector3d& start_m,
                      const Eigen::Vector3d& goal_m, const AStarOptions& options,
                      std::vector<Eigen::Vector3i>* path) {
  AStarSearch search(esdf, options);
  return search.Find(start_m, goal_m, path);
}

}  // namespace eva
