#include "eva/map/octomap_loader.h"

#include <octomap/AbstractOcTree.h>
#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <iterator>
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
  std::streamoff data_offset = 0;  // Where the node stream starts.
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
      h.data_offset = in.tellg();
      return h;
    }
    if (key == "id") words >> h.id;
    if (key == "size" && !(words >> h.size)) h.size = -1;
  }
  throw Error(path + ": OctoMap header is incomplete (needs id, size and data lines)");
}

// Walks the node stream as OctoMap's readers will, before they do: they
// recurse with no depth limit and keep creating children from stale bytes
// once the stream has ended, so a truncated or corrupt tree made them
// allocate gigabytes (found by fuzz_octomap). Binary (.bt): every inner node
// is 2 bytes of 2-bit child codes (01 free, 10 occupied, 11 inner, read
// little end first); full (.ot): every node is its value (value_bytes) and
// a byte of child bits. The tree is 16 levels deep, and must hold exactly
// header.size nodes.
void CheckNodeStream(const std::string& path, const OctomapHeader& header, bool binary,
                     int value_bytes) {
  constexpr int kTreeDepth = 16;
  std::ifstream in(path, std::ios::binary);
  in.seekg(header.data_offset);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto fail = [&](const std::string& why) {
    throw Error(path + ": OctoMap tree is truncated or corrupt (" + why + ")");
  };
  size_t pos = 0;
  int64_t nodes = 1;             // The root.
  std::vector<int> stack = {0};  // Depths of the nodes whose records come next.
  while (!stack.empty()) {
    const int depth = stack.back();
    stack.pop_back();
    const size_t record = binary ? 2 : static_cast<size_t>(value_bytes) + 1;
    if (bytes.size() - pos < record) fail("the data ends inside a node");
    std::vector<int> inner;  // Children whose records follow, in order.
    for (int i = 0; i < 8; ++i) {
      bool child = false, recurse = false;
      if (binary) {
        const auto c = static_cast<unsigned char>(bytes[pos + (i < 4 ? 0 : 1)]);
        const int code = (c >> (2 * (i % 4))) & 3;
        child = code != 0;
        recurse = code == 3;
      } else {
        child = recurse = ((static_cast<unsigned char>(bytes[pos + record - 1]) >> i) & 1) != 0;
      }
      if (!child) continue;
      if (depth + 1 > kTreeDepth || (recurse && depth + 1 == kTreeDepth && binary)) {
        fail("deeper than " + std::to_string(kTreeDepth) + " levels");
      }
      if (++nodes > header.size) {
        fail("more nodes than the header's " + std::to_string(header.size));
      }
      if (recurse) inner.push_back(depth + 1);
    }
    pos += record;
    stack.insert(stack.end(), inner.rbegin(), inner.rend());
  }
  if (nodes != header.size) {
    fail(std::to_string(nodes) + " of " + std::to_string(header.size) + " nodes in the data");
  }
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
    CheckNodeStream(path, header, true, 0);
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
    // OcTree nodes hold a float log-odds; ColorOcTree nodes also 3 colour bytes.
    if (header.id != "OcTree" && header.id != "ColorOcTree") {
      throw Error(path + ": OctoMap tree type '" + header.id +
                  "' is not supported (expected OcTree or ColorOcTree)");
    }
    CheckNodeStream(path, header, false, header.id == "OcTree" ? 4 : 7);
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
