#include "eva/map/octomap_loader.h"

#include <gtest/gtest.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>

#include "eva/common/error.h"
#include "eva/map/map_loader.h"
#include "test_util.h"

namespace eva {
namespace {

TEST(OctomapLoaderTest, ReadsGeb079WithEveryOccupiedVoxelAtTheTreesResolution) {
  const std::string path = test::SourcePath("maps/octomap_geb079.bt");
  OctomapReadSummary s;
  ReadOctomapOccupiedBoxes(path, &s);
  EXPECT_EQ(s.nodes, 532566);
  EXPECT_DOUBLE_EQ(s.resolution_m, 0.08);

  // Reference from OctoMap itself: expand the tree (no pruned leaves left) and
  // count the occupied finest-level leaves.
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path));
  tree.expand();
  int64_t occupied = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    occupied += tree.isNodeOccupied(*it) ? 1 : 0;
  }
  MapLoadOptions o;
  o.inflation_radius_m = 0.0;
  const LoadedMap m = LoadMap(path, o);
  EXPECT_DOUBLE_EQ(m.grid.spec().resolution_m, 0.08);
  EXPECT_EQ(m.grid.CountOccupied(), occupied);
  EXPECT_GT(occupied, s.occupied_leaves);  // Pruned leaves expanded to several voxels.
}

octomap::OcTree SmallTree() {
  octomap::OcTree tree(0.05);
  // A pruned 0.2 m block (4^3 finest voxels) and single voxels.
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k)
        tree.updateNode(0.025 + 0.05 * i, 0.025 + 0.05 * j, 0.025 + 0.05 * k, true);
  tree.updateNode(1.025, -0.475, 0.325, true);
  tree.updateNode(0.525, -0.225, 0.125, false);  // Free: not an obstacle.
  tree.updateInnerOccupancy();
  tree.prune();
  return tree;
}

TEST(OctomapLoaderTest, ReadsBinaryAndFullTreesWrittenByOctoMap) {
  const std::string dir = test::ScratchDir("octomap_write");
  octomap::OcTree tree = SmallTree();
  ASSERT_TRUE(tree.writeBinary(dir + "/t.bt"));
  ASSERT_TRUE(tree.write(dir + "/t.ot"));
  for (const std::string name : {"t.bt", "t.ot"}) {
    OctomapReadSummary s;
    const auto boxes = ReadOctomapOccupiedBoxes(dir + "/" + name, &s);
    EXPECT_EQ(s.occupied_leaves, 2) << name;  // The pruned block and the single voxel.
    MapLoadOptions o;
    o.inflation_radius_m = 0.0;
    const LoadedMap m = LoadMap(dir + "/" + name, o);
    EXPECT_EQ(m.grid.CountOccupied(), 65) << name;
    const GridSpec& g = m.grid.spec();
    const Eigen::Vector3i single = g.VoxelOf(Eigen::Vector3d(1.025, -0.475, 0.325));
    const Eigen::Vector3i in_block = g.VoxelOf(Eigen::Vector3d(0.175, 0.125, 0.025));
    const Eigen::Vector3i free = g.VoxelOf(Eigen::Vector3d(0.525, -0.225, 0.125));
    ASSERT_TRUE(g.Contains(single) && g.Contains(in_block) && g.Contains(free));
    EXPECT_TRUE(m.grid.IsOccupied(single));
    EXPECT_TRUE(m.grid.IsOccupied(in_block));
    EXPECT_FALSE(m.grid.IsOccupied(free));
    // Bounds from the data: the block's min corner and the single voxel's max.
    EXPECT_LT((g.origin_m - Eigen::Vector3d(0, -0.5, 0)).norm(), 1e-9);
    EXPECT_LT((g.MaxCorner() - Eigen::Vector3d(1.05, 0.2, 0.35)).norm(), 1e-9);
  }
}

TEST(OctomapLoaderTest, ReadsAColorOcTree) {
  const std::string path = test::ScratchDir("octomap_color") + "/c.ot";
  octomap::ColorOcTree tree(0.1);
  tree.updateNode(0.05, 0.05, 0.05, true);
  tree.updateNode(0.55, 0.05, 0.05, true);
  tree.setNodeColor(0.05, 0.05, 0.05, 255, 0, 0);
  ASSERT_TRUE(tree.write(path));
  OctomapReadSummary s;
  EXPECT_EQ(ReadOctomapOccupiedBoxes(path, &s).size(), 2u);
  EXPECT_EQ(s.tree_type, "ColorOcTree");
  MapLoadOptions o;
  o.inflation_radius_m = 0.0;
  EXPECT_EQ(LoadMap(path, o).grid.CountOccupied(), 2);
}

TEST(OctomapLoaderTest, BadTreesGiveAClearError) {
  const std::string dir = test::ScratchDir("octomap_bad");
  octomap::OcTree tree = SmallTree();
  ASSERT_TRUE(tree.writeBinary(dir + "/full.bt"));
  std::filesystem::copy_file(test::SourcePath("maps/octomap_geb079.bt"), dir + "/cut.bt");
  std::filesystem::resize_file(dir + "/cut.bt", 100000);
  std::ofstream(dir + "/text.bt") << "hello\n";
  std::ofstream(dir + "/text.ot") << "# Octomap OcTree file\nid OcTree\nsize 3\nres 0.1\ndata\n";
  std::ofstream(dir + "/empty.ot").close();
  for (const std::string name : {"cut.bt", "text.bt", "text.ot", "empty.ot", "missing.bt"}) {
    const std::string path = dir + "/" + name;
    try {
      ReadOctomapOccupiedBoxes(path, nullptr);
      ADD_FAILURE() << "expected an error for " << name;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace eva

namespace eva {
namespace {

// Found by the fuzzer (tests/fuzz/regressions/octomap): a corrupt node
// stream that OctoMap's reader would grow into gigabytes of nodes.
TEST(OctomapLoaderTest, RejectsARunawayNodeStreamBeforeOctomapReadsIt) {
  // The fuzz input after its format byte (0: .bt).
  const std::string input = test::SourcePath("tests/fuzz/regressions/octomap/runaway_tree.bt");
  std::ifstream in(input, std::ios::binary);
  in.get();
  const std::string dir = test::ScratchDir("octomap_runaway");
  std::ofstream(dir + "/tree.bt", std::ios::binary) << in.rdbuf();
  try {
    ReadOctomapOccupiedBoxes(dir + "/tree.bt", nullptr);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("OctoMap tree is truncated or corrupt"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace eva
