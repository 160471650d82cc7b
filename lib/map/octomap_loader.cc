#include "eva/map/octomap_loader.h"

#include <octomap/AbstractOcTree.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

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

// The text header both file kinds start with: a magic line, then "id",
// "size" (the node count) and "res" lines up to "data".
struct OctomapHeader {
  std::string id;
  int64_t size = -1;
};

OctomapHeader ReadHeader(const std::string& path, const std::string& magic) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  std::getline(in, line);
  if (line.rfind(magic, 0) != 0) {
    throw Error(path + ": not an OctoMap file (missing the '" + magic + "' header)");
  }
  OctomapHeader h;
  for (int i = 0; i < 20 && std::getline(in, line); ++i) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "data") {
      if (h.id.empty() || h.size < 0) break;
      return h;
    }
    if (key == "id") words >> h.id;
    if (key == "size" && !(words >> h.size)) h.size = -1;
  }
  throw Error(path + ": OctoMap header is incomplete (needs id, size and data lines)");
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
  // OctoMap's readers report a short body only on the console; a failed stream
  // or a node count that differs from the header's is how it shows here.
  const char* truncated = ": OctoMap tree is truncated or corrupt (";
  if (ext == ".bt") {
    const OctomapHeader header = ReadHeader(path, "# Octomap OcTree binary file");
    std::ifstream in(path, std::ios::binary);
    octomap::OcTree tree(0.1);
    if (!tree.readBinary(in) || in.fail() || static_cast<int64_t>(tree.size()) != header.size) {
      throw Error(path + truncated + std::to_string(tree.size()) + " of " +
                  std::to_string(header.size) + " nodes read)");
    }
    s.tree_type = "OcTree";
    boxes = OccupiedBoxes(tree, &s);
  } else {
    const OctomapHeader header = ReadHeader(path, "# Octomap OcTree file");
    std::ifstream in(path, std::ios::binary);
    std::unique_ptr<octomap::AbstractOcTree> tree(octomap::AbstractOcTree::read(in));
    if (!tree || in.fail() || static_cast<int64_t>(tree->size()) != header.size) {
      throw Error(path + truncated + (tree ? std::to_string(tree->size()) : std::string("no")) +
                  " of " + std::to_string(header.size) + " nodes read)");
    }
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
