#include "eva/map/octomap_loader.h"

#include <octomap/AbstractOcTree.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "eva/common/error.h"

namespace eva {
namespace {

template <typename Tree>
std::vector<Eigen::AlignedBox3d> OccupiedBoxes(const Tree& tree, OctomapReadSummary* s) {
  std::vector<Eigen::AlignedBox3d> boxes;
  s->resolution_m = tree.getResolution();
  s->nodes = static_cast<int64_t>(tree.size());
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) {
      ++s->free_leaves;
      continue;
    }
    ++s->occupied_leaves;
    const double half = 0.5 * it.getSize();
    const Eigen::Vector3d c(it.getX(), it.getY(), it.getZ());
    boxes.emplace_back(c.array() - half, c.array() + half);
  }
  return boxes;
}

}  // namespace

std::vector<Eigen::AlignedBox3d> ReadOctomapOccupiedBoxes(const std::string& path,
                                                         OctomapReadSummary* summary) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such file");
  const auto size = std::filesystem::file_size(path, ec);
  if (size == 0) throw Error(path + ": empty file");
  const std::string ext = std::filesystem::path(path).extension().string();

  OctomapReadSummary s;
  std::vector<Eigen::AlignedBox3d> boxes;
  if (ext == ".bt") {
    std::ifstream in(path, std::ios::binary);
    std::string first_line;
    std::getline(in, first_line);
    if (first_line.rfind("# Octomap OcTree binary file", 0) != 0) {
      throw Error(path + ": not an OctoMap binary tree (missing '# Octomap OcTree binary file' "
                         "header)");
    }
    in.seekg(0);
    octomap::OcTree tree(0.1);
    // readBinary returns false on a bad header; a truncated body leaves the
    // stream failed, which is checked as well.
    if (!tree.readBinary(in) || in.bad() || (in.fail() && !in.eof())) {
      throw Error(path + ": OctoMap binary tree is truncated or corrupt");
    }
    if (in.eof() && in.fail()) throw Error(path + ": OctoMap binary tree is truncated");
    s.tree_type = "OcTree";
    boxes = OccupiedBoxes(tree, &s);
  } else {
    std::ifstream in(path, std::ios::binary);
    std::string first_line;
    std::getline(in, first_line);
    if (first_line.rfind("# Octomap OcTree file", 0) != 0) {
      throw Error(path + ": not an OctoMap tree (missing '# Octomap OcTree file' header)");
    }
    in.seekg(0);
    std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(in));
    if (!tree || in.bad()) throw Error(path + ": OctoMap tree is truncated or corrupt");
    s.tree_type = tree->getTreeType();
    if (auto* t = dynamic_cast<octomap::OcTree*>(tree.get())) {
      boxes = OccupiedBoxes(*t, &s);
    } else if (auto* c = dynamic_cast<octomap::ColorOcTree*>(tree.get())) {
      boxes = OccupiedBoxes(*c, &s);
    } else {
      throw Error(path + ": OctoMap tree type '" + s.tree_type +
                  "' is not supported (expected OcTree or ColorOcTree)");
    }
  }
  if (summary != nullptr) *summary = s;
  return boxes;
}

}  // namespace eva
