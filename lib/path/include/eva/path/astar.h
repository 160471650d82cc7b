// A* guide path search on the voxel grid of an Esdf (paper Sec. IV-A, first
// layer).
//
// Nodes are voxels, 26-connected, with edge cost the Euclidean distance
// between centres. A voxel is blocked when the ESDF at its centre is below
// `clearance_m` (the original planner's margin of 0.3 m), or when its centre
// lies outside the optional height band. The heuristic is the exact
// 26-connected (octile) distance, admissible and consistent, so the path is a
// shortest one on this graph; ties in f = g + h are broken towards the larger
// g (the node nearer the goal), which keeps the result optimal and expands
// fewer nodes in open space. The search is bounded in expanded nodes and in
// time; it reports why it stopped.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eva/map/esdf.h"

namespace eva {

struct AStarOptions {
  double clearance_m = 0.3;       // Voxels closer than this to obstacles are blocked.
  std::optional<double> min_z_m;  // Height band: voxel centres below are blocked.
  std::optional<double> max_z_m;  // Voxel centres above are blocked.
  // f = g + weight h. 1 (default): optimal paths. Above 1 (weighted A*):
  // paths at most `weight` times longer than the shortest, found with far
  // fewer expansions.
  double heuristic_weight = 1.0;
  int64_t max_expansions = 20'000'000;
  double max_time_s = 5.0;

  bool IsValid(std::string* error) const;
};

enum class AStarStatus {
  kSuccess,
  kStartOutsideMap,
  kGoalOutsideMap,
  kStartBlocked,
  kGoalBlocked,
  kNoPath,  // The reachable free space was exhausted.
  kExpansionLimit,
  kTimeLimit,
};

std::string AStarStatusName(AStarStatus status);

struct AStarSummary {
  AStarStatus status = AStarStatus::kNoPath;
  std::string message;  // One sentence; names the start or goal when it is at fault.
  int64_t expansions = 0;
  double time_ms = 0.0;
  double path_length_m = 0.0;  // Along the voxel centres.

  bool ok() const { return status == AStarStatus::kSuccess; }
};

// A search that keeps its per-voxel buffers between calls, so that repeated
// searches on one map (the replanning loop) do not pay for allocating and
// faulting in memory each time: stamps mark what the current search has
// touched, nothing is cleared. A voxel's stamp and state share one word and
// its cost and parent one record, so a visit reads two places in memory,
// not four. Holds a reference to the Esdf, which must outlive it; the field
// may change between searches (nothing is cached).
class AStarSearch {
 public:
  AStarSearch(const Esdf& esdf, const AStarOptions& options);

  // Finds a path of voxels from the voxel containing `start_m` to the voxel
  // containing `goal_m`: a shortest one with heuristic_weight 1. On success
  // `path` holds the voxels from start to goal (inclusive); otherwise it is
  // empty.
  AStarSummary Find(const Eigen::Vector3d& start_m, const Eigen::Vector3d& goal_m,
                    std::vector<Eigen::Vector3i>* path);

 private:
  const Esdf* esdf_;
  AStarOptions options_;
  int64_t stride_y_ = 0, stride_z_ = 0;  // Of the grid padded by one voxel.
  // Per voxel of the padded grid: its round (stamp) times 4 plus its state
  // in that round; the state and the voxel's node are valid where the
  // stamp is round_.
  uint32_t round_ = 0;
  std::vector<uint32_t> tag_;
  struct Node {
    double g;        // Cost from the start (m / resolution).
    int64_t parent;  // Padded index of the parent, -1 at the start.
  };
  std::unique_ptr<Node[]> node_;
  struct OpenEntry {
    double f;
    double g;
    int64_t index;
    // Smallest f first; among equal f, the largest g.
    bool operator<(const OpenEntry& o) const { return f != o.f ? f > o.f : g < o.g; }
  };
  std::vector<OpenEntry> open_;  // A heap of the open voxels (Find's).
};

// One search with a fresh AStarSearch.
AStarSummary FindPath(const Esdf& esdf, const Eigen::Vector3d& start_m,
                      const Eigen::Vector3d& goal_m, const AStarOptions& options,
                      std::vector<Eigen::Vector3i>* path);

// True when A* with these options may enter voxel v (inside the grid, clear
// of obstacles, inside the height band).
bool IsTraversable(const Esdf& esdf, const Eigen::Vector3i& v, const AStarOptions& options);

// The centre of the traversable voxel nearest to p_m within max_distance_m,
// if there is one (ties: the first in x-fastest order). The replanning loop
// starts A* there when the vehicle itself is closer to an obstacle than the
// clearance.
std::optional<Eigen::Vector3d> NearestTraversable(const Esdf& esdf, const Eigen::Vector3d& p_m,
                                                  const AStarOptions& options,
                                                  double max_distance_m);

}  // namespace eva
