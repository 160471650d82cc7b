// Reading triangle meshes (OBJ, STL ascii/binary, PLY, DAE and every other
// format assimp imports) as obstacle surfaces.
//
// Polygons are triangulated and node transforms applied (assimp's
// Triangulate and PreTransformVertices steps), so the triangles are in the
// file's world frame, in the file's units (metres assumed). Point and line
// primitives are skipped and counted. Throws eva::Error naming the file when
// assimp cannot read it or it holds no triangle.
#pragma once

#include <string>
#include <vector>

#include "eva/map/obstacle_geometry.h"

namespace eva {

struct MeshReadSummary {
  int64_t meshes = 0;
  int64_t vertices = 0;
  int64_t triangles = 0;
  int64_t skipped_primitives = 0;  // Points and lines.
};

std::vector<Triangle> ReadMeshTriangles(const std::string& path, MeshReadSummary* summary);
// The same from bytes in memory (assimp's memory reader), the format given
// by `extension` ("obj", ".stl", ...); `name` stands for the file in
// messages. Formats that refer to other files (OBJ materials) read without
// them.
std::vector<Triangle> ReadMeshTrianglesFromMemory(const std::string& bytes,
                                                  const std::string& extension,
                                                  const std::string& name,
                                                  MeshReadSummary* summary);

// True when assimp can import files with this extension ("obj", ".stl", ...).
bool IsMeshExtensionSupported(const std::string& extension);

}  // namespace eva
