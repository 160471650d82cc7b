// Reading OctoMap files (.bt binary occupancy trees, .ot full trees) as solid
// obstacle boxes.
//
// Every occupied leaf, at whatever depth the tree pruned it to, becomes one
// axis-aligned cube of the leaf's size (a pruned leaf at depth 14 of a 0.05 m
// tree is a 0.2 m cube). Rasterized at the tree's own resolution with bounds
// taken from the data, each leaf expands to exactly its voxels of the tree's
// resolution. Free and unknown leaves are not obstacles. Throws eva::Error
// naming the file when it is not a readable OcTree.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace eva {

struct OctomapReadSummary {
  std::string tree_type;      // "OcTree" (also for .bt files) or the .ot tree's type.
  double resolution_m = 0.0;  // Finest voxel size of the tree.
  int64_t nodes = 0;          // All nodes of the tree.
  int64_t occupied_leaves = 0;
  int64_t free_leaves = 0;
};

std::vector<Eigen::AlignedBox3d> ReadOctomapOccupiedBoxes(const std::string& path,
                                                          OctomapReadSummary* summary);

}  // namespace eva
