// Meshes through assimp's memory reader, the format chosen by the first
// byte: eva/map/mesh_loader.h.
#include "eva/map/mesh_loader.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const char* const kFormats[] = {"obj", "stl", "ply", "dae", "off"};
  if (size == 0) return 0;
  const std::string format = kFormats[data[0] % 5];
  try {
    eva::MeshReadSummary summary;
    eva::ReadMeshTrianglesFromMemory(std::string(reinterpret_cast<const char*>(data + 1), size - 1),
                                     format, "input." + format, &summary);
  } catch (const eva::Error&) {
  }
  return 0;
}
