#include "eva/map/mesh_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"

namespace eva {

namespace {

// ".ply" for "ply", ".PLY" or ".ply".
std::string LowerExtension(std::string ext) {
  if (ext.empty() || ext[0] != '.') ext = "." + ext;
  return LowerCase(ext);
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

// Runs `import` in a child process and returns what it read: assimp's
// importers crash on some malformed files (its COLLADA importer dereferences
// a null pointer on one found by fuzz_mesh), and a crash in a library must
// not take eva down. The child sends the triangles, or its eva::Error
// message, through a pipe; a child that dies is reported as an error naming
// the file. (The child only imports and writes; glibc's allocator is safe to
// use after fork.)
std::vector<Triangle> ImportInChild(
    const std::string& name, MeshReadSummary* summary,
    const std::function<std::vector<Triangle>(MeshReadSummary*)>& import) {
  int fds[2];
  if (pipe(fds) != 0) throw Error(name + ": cannot create a pipe for the mesh importer");
  const pid_t child = fork();
  if (child < 0) {
    close(fds[0]);
    close(fds[1]);
    throw Error(name + ": cannot start the mesh importer");
  }
  if (child == 0) {
    close(fds[0]);
    std::string out;
    const auto put = [&out](const void* data, size_t bytes) {
      out.append(static_cast<const char*>(data), bytes);
    };
    try {
      MeshReadSummary s;
      const std::vector<Triangle> triangles = import(&s);
      const char ok = 1;
      const uint64_t n = triangles.size();
      put(&ok, 1);
      put(&s, sizeof(s));
      put(&n, sizeof(n));
      for (const Triangle& t : triangles) {
        for (const Eigen::Vector3d* v : {&t.a, &t.b, &t.c}) put(v->data(), 3 * sizeof(double));
      }
    } catch (const std::exception& e) {
      const char ok = 0;
      put(&ok, 1);
      put(e.what(), std::strlen(e.what()));
    }
    for (size_t done = 0; done < out.size();) {
      const ssize_t w = write(fds[1], out.data() + done, out.size() - done);
      if (w <= 0) _exit(3);
      done += static_cast<size_t>(w);
    }
    close(fds[1]);
    _exit(0);
  }
  close(fds[1]);
  std::string in;
  char buffer[65536];
  for (ssize_t r; (r = read(fds[0], buffer, sizeof(buffer))) != 0;) {
    if (r < 0 && errno == EINTR) continue;
    if (r < 0) break;
    in.append(buffer, static_cast<size_t>(r));
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || in.empty()) {
    throw Error(name + ": the mesh importer (assimp) crashed on this file" +
                (WIFSIGNALED(status) ? " (signal " + std::to_string(WTERMSIG(status)) + ")"
                                     : std::string()));
  }
  if (in[0] == 0) throw Error(in.substr(1));
  MeshReadSummary s;
  uint64_t n = 0;
  if (in.size() < 1 + sizeof(s) + sizeof(n)) throw Error(name + ": the mesh importer failed");
  std::memcpy(&s, in.data() + 1, sizeof(s));
  std::memcpy(&n, in.data() + 1 + sizeof(s), sizeof(n));
  const size_t begin = 1 + sizeof(s) + sizeof(n);
  if ((in.size() - begin) / (9 * sizeof(double)) != n) {
    throw Error(name + ": the mesh importer failed");
  }
  std::vector<Triangle> triangles(n);
  for (uint64_t i = 0; i < n; ++i) {
    double v[9];
    std::memcpy(v, in.data() + begin + i * sizeof(v), sizeof(v));
    triangles[i] = {Eigen::Vector3d(v[0], v[1], v[2]), Eigen::Vector3d(v[3], v[4], v[5]),
                    Eigen::Vector3d(v[6], v[7], v[8])};
  }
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
  return ImportInChild(path, summary, [&](MeshReadSummary* s) {
    Assimp::Importer importer;
    const aiScene* scene =
        Triangulated(importer, importer.ReadFile(path, aiProcess_ValidateDataStructure));
    return TrianglesOfScene(scene, importer, path, s);
  });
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
  return ImportInChild(name, summary, [&](MeshReadSummary* s) {
    Assimp::Importer importer;
    const aiScene* scene =
        Triangulated(importer, importer.ReadFileFromMemory(bytes.data(), bytes.size(),
                                                           aiProcess_ValidateDataStructure,
                                                           ext.substr(1).c_str()));
    return TrianglesOfScene(scene, importer, name, s);
  });
}

}  // namespace eva
