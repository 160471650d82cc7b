#include "eva/map/mesh_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>

#include "eva/common/error.h"

namespace eva {

namespace {

// assimp 5.2's PLY reader loops forever on a header without end_header, so
// PLY headers are checked before assimp sees them.
void CheckPlyHeader(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".ply") return;
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (int i = 0; i < 1000 && std::getline(in, line); ++i) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (i == 0 && line != "ply") throw Error(path + ": not a PLY file (no 'ply' magic line)");
    if (line == "end_header") return;
  }
  throw Error(path + ": PLY header has no end_header line");
}

}  // namespace

bool IsMeshExtensionSupported(const std::string& extension) {
  if (extension.empty()) return false;
  Assimp::Importer importer;
  return importer.IsExtensionSupported(extension[0] == '.' ? extension : "." + extension);
}

std::vector<Triangle> ReadMeshTriangles(const std::string& path, MeshReadSummary* summary) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path + ": no such file");
  if (std::filesystem::file_size(path, ec) == 0) throw Error(path + ": empty file");
  CheckPlyHeader(path);
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(path, aiProcess_Triangulate | aiProcess_PreTransformVertices |
                                  aiProcess_JoinIdenticalVertices);
  if (scene == nullptr) {
    throw Error(path + ": not a readable mesh (" + importer.GetErrorString() + ")");
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw Error(path + ": the mesh file is incomplete or corrupt");
  }
  std::vector<Triangle> triangles;
  MeshReadSummary s;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    ++s.meshes;
    s.vertices += mesh->mNumVertices;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) {
        ++s.skipped_primitives;
        continue;
      }
      Eigen::Vector3d v[3];
      bool valid = true;
      for (int i = 0; i < 3; ++i) {
        const unsigned idx = face.mIndices[i];
        if (idx >= mesh->mNumVertices) {
          valid = false;
          break;
        }
        const aiVector3D& p = mesh->mVertices[idx];
        v[i] = Eigen::Vector3d(p.x, p.y, p.z);
        valid = valid && v[i].allFinite();
      }
      if (!valid) {
        ++s.skipped_primitives;
        continue;
      }
      triangles.push_back({v[0], v[1], v[2]});
    }
  }
  s.triangles = static_cast<int64_t>(triangles.size());
  if (triangles.empty()) throw Error(path + ": the mesh holds no triangle");
  if (summary != nullptr) *summary = s;
  return triangles;
}

}  // namespace eva
