#include "eva/map/mesh_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "eva/common/error.h"

namespace eva {

namespace {

// ".ply" for "ply", ".PLY" or ".ply".
std::string LowerExtension(std::string ext) {
  if (ext.empty() || ext[0] != '.') ext = "." + ext;
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// assimp 5.2's PLY reader loops forever on a header without end_header, so
// PLY headers are checked before assimp sees them.
void CheckPlyHeader(std::istream& in, const std::string& name) {
  std::string line;
  for (int i = 0; i < 1000 && std::getline(in, line); ++i) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (i == 0 && line != "ply") throw Error(name + ": not a PLY file (no 'ply' magic line)");
    if (line == "end_header") return;
  }
  throw Error(name + ": PLY header has no end_header line");
}

// Triangulation and node transforms run after the import, and the
// triangulation only when a face has more than three corners: assimp 5.2's
// Triangulate step aborts the process (an ai_assert) on a mesh without
// polygons whose flags claim some, which a malformed PLY with an empty face
// produced (found by fuzz_mesh).
const aiScene* Triangulated(Assimp::Importer& importer, const aiScene* imported) {
  if (imported == nullptr) return nullptr;
  bool polygons = false;
  for (unsigned m = 0; m < imported->mNumMeshes; ++m) {
    const aiMesh* mesh = imported->mMeshes[m];
    for (unsigned f = 0; f < mesh->mNumFaces && !polygons; ++f) {
      polygons = mesh->mFaces[f].mNumIndices > 3;
    }
  }
  return importer.ApplyPostProcessing(aiProcess_PreTransformVertices |
                                      (polygons ? aiProcess_Triangulate : 0u));
}

// The triangles of an imported scene (`scene` may be null: assimp failed).
std::vector<Triangle> TrianglesOfScene(const aiScene* scene, const Assimp::Importer& importer,
                                       const std::string& name, MeshReadSummary* summary) {
  if (scene == nullptr) {
    throw Error(name + ": not a readable mesh (" + importer.GetErrorString() + ")");
  }
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0) {
    throw Error(name + ": the mesh file is incomplete or corrupt");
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
  if (triangles.empty()) throw Error(name + ": the mesh holds no triangle");
  if (summary != nullptr) *summary = s;
  return triangles;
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
  if (LowerExtension(std::filesystem::path(path).extension().string()) == ".ply") {
    std::ifstream in(path, std::ios::binary);
    CheckPlyHeader(in, path);
  }
  Assimp::Importer importer;
  const aiScene* scene =
      Triangulated(importer, importer.ReadFile(path, aiProcess_ValidateDataStructure));
  return TrianglesOfScene(scene, importer, path, summary);
}

std::vector<Triangle> ReadMeshTrianglesFromMemory(const std::string& bytes,
                                                  const std::string& extension,
                                                  const std::string& name,
                                                  MeshReadSummary* summary) {
  if (bytes.empty()) throw Error(name + ": empty file");
  const std::string ext = LowerExtension(extension);
  if (ext == ".ply") {
    std::istringstream in(bytes);
    CheckPlyHeader(in, name);
  }
  Assimp::Importer importer;
  const aiScene* scene =
      Triangulated(importer, importer.ReadFileFromMemory(bytes.data(), bytes.size(),
                                                         aiProcess_ValidateDataStructure,
                                                         ext.substr(1).c_str()));
  return TrianglesOfScene(scene, importer, name, summary);
}

}  // namespace eva
