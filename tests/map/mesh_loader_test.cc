#include "eva/map/mesh_loader.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <fstream>

#include "eva/common/error.h"
#include "eva/map/map_loader.h"
#include "test_util.h"

namespace eva {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The cube [0.25, 1.75]^3 as an OBJ with 12 triangles.
std::string WriteCubeObj(const std::string& dir) {
  const std::string path = dir + "/cube.obj";
  std::ofstream out(path);
  for (int i = 0; i < 8; ++i) {
    out << "v " << ((i & 1) ? 1.75 : 0.25) << " " << ((i & 2) ? 1.75 : 0.25) << " "
        << ((i & 4) ? 1.75 : 0.25) << "\n";
  }
  // Faces of the cube (1-based vertex indices), two triangles each.
  const int quads[6][4] = {{1, 3, 4, 2}, {5, 6, 8, 7}, {1, 2, 6, 5},
                           {3, 7, 8, 4}, {1, 5, 7, 3}, {2, 4, 8, 6}};
  for (const auto& q : quads) {
    out << "f " << q[0] << " " << q[1] << " " << q[2] << "\n";
    out << "f " << q[0] << " " << q[2] << " " << q[3] << "\n";
  }
  return path;
}

MapLoadOptions CubeOptions(bool fill) {
  MapLoadOptions o;
  o.resolution_m = 0.1;
  o.bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(2.0));
  o.inflation_radius_m = 0.0;
  o.fill_closed_meshes = fill;
  return o;
}

// Closed form: a voxel's cube touches the surface of the solid cube C iff it
// meets the closed C and is not inside C's open interior; with `fill`, iff it
// meets the closed C.
bool ExpectedCubeVoxel(const GridSpec& spec, const Eigen::Vector3i& v, bool fill) {
  const Eigen::Vector3d lo = spec.origin_m + v.cast<double>() * spec.resolution_m;
  const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(spec.resolution_m);
  const double a = 0.25, b = 1.75, eps = 1e-9;
  const bool meets = (lo.array() <= b + eps).all() && (hi.array() >= a - eps).all();
  const bool interior = (lo.array() > a + eps).all() && (hi.array() < b - eps).all();
  return meets && (fill || !interior);
}

void ExpectCube(const OccupancyGrid& grid, bool fill) {
  int64_t expected_count = 0;
  for (int64_t i = 0; i < grid.spec().NumVoxels(); ++i) {
    const Eigen::Vector3i v = grid.spec().VoxelOfIndex(i);
    const bool expected = ExpectedCubeVoxel(grid.spec(), v, fill);
    expected_count += expected;
    ASSERT_EQ(grid.IsOccupied(i), expected) << "voxel " << v.transpose();
  }
  EXPECT_EQ(expected_count, fill ? 16 * 16 * 16 : 16 * 16 * 16 - 14 * 14 * 14);
}

TEST(MeshLoaderTest, VoxelizesTheSurfaceExactlyAndFillsClosedSolids) {
  const std::string obj = WriteCubeObj(test::ScratchDir("mesh_cube"));
  MeshReadSummary s;
  EXPECT_EQ(ReadMeshTriangles(obj, &s).size(), 12u);
  EXPECT_EQ(s.triangles, 12);
  ExpectCube(LoadMap(obj, CubeOptions(false)).grid, false);
  const LoadedMap filled = LoadMap(obj, CubeOptions(true));
  ExpectCube(filled.grid, true);
  EXPECT_EQ(filled.summary.filled_voxels, 14 * 14 * 14);
}

TEST(MeshLoaderTest, ReadsFilesWrittenByAssimpsExporters) {
  const std::string dir = test::ScratchDir("mesh_export");
  const std::string obj = WriteCubeObj(dir);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(obj, aiProcess_Triangulate);
  ASSERT_NE(scene, nullptr);
  Assimp::Exporter exporter;
  const std::pair<const char*, const char*> formats[] = {
      {"stl", "ascii.stl"},   {"stlb", "binary.stl"},  {"ply", "ascii.ply"},
      {"plyb", "binary.ply"}, {"collada", "cube.dae"}, {"obj", "again.obj"}};
  for (const auto& [format, name] : formats) {
    const std::string path = dir + "/" + name;
    ASSERT_EQ(exporter.Export(scene, format, path), AI_SUCCESS)
        << format << ": " << exporter.GetErrorString();
    ExpectCube(LoadMap(path, CubeOptions(false)).grid, false);
  }
}

// The memory reader (what the fuzz target feeds) reads the same triangles as
// the file reader, in every exported format, and rejects the same bad input.
TEST(MeshLoaderTest, MemoryReaderMatchesTheFileReader) {
  const std::string dir = test::ScratchDir("mesh_memory");
  const std::string obj = WriteCubeObj(dir);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(obj, aiProcess_Triangulate);
  ASSERT_NE(scene, nullptr);
  Assimp::Exporter exporter;
  const std::pair<const char*, const char*> formats[] = {
      {"stlb", "stl"}, {"ply", "ply"}, {"collada", "dae"}, {"obj", "obj"}};
  for (const auto& [format, extension] : formats) {
    const std::string path = dir + "/cube." + extension;
    ASSERT_EQ(exporter.Export(scene, format, path), AI_SUCCESS) << format;
    MeshReadSummary from_file, from_memory;
    const std::vector<Triangle> a = ReadMeshTriangles(path, &from_file);
    const std::vector<Triangle> b =
        ReadMeshTrianglesFromMemory(Slurp(path), extension, "cube", &from_memory);
    ASSERT_EQ(a.size(), 12u) << format;
    ASSERT_EQ(b.size(), a.size()) << format;
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].a, b[i].a) << format;
      EXPECT_EQ(a[i].c, b[i].c) << format;
    }
  }
  EXPECT_THROW(ReadMeshTrianglesFromMemory("ply\nformat ascii 1.0\n", ".PLY", "bad", nullptr),
               Error);
  EXPECT_THROW(ReadMeshTrianglesFromMemory("", "obj", "empty", nullptr), Error);
}

// Found by the fuzzer (tests/fuzz/regressions/mesh): a PLY with an empty
// face, on which assimp's triangulation aborted the process.
TEST(MeshLoaderTest, APlyWithAnEmptyFaceIsAnErrorNotAnAbort) {
  std::string bytes = Slurp(test::SourcePath("tests/fuzz/regressions/mesh/ply_empty_face"));
  bytes.erase(0, 1);  // The fuzz target's format byte.
  EXPECT_THROW(ReadMeshTrianglesFromMemory(bytes, "ply", "empty_face.ply", nullptr), Error);
}

// Found by the fuzzer (tests/fuzz/regressions/mesh): a COLLADA file on which
// assimp's importer dereferences a null pointer. The import runs in a child
// process, so this is an error, not a crash of eva.
TEST(MeshLoaderTest, AnImporterCrashIsAnError) {
  std::string bytes = Slurp(test::SourcePath("tests/fuzz/regressions/mesh/collada_importer_segv"));
  bytes.erase(0, 1);  // The fuzz target's format byte.
  try {
    ReadMeshTrianglesFromMemory(bytes, "dae", "bad.dae", nullptr);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.dae: the mesh importer (assimp) crashed", 0), 0u)
        << e.what();
  }
}

TEST(MeshLoaderTest, BoundsFromTheDataEncloseTheMesh) {
  const std::string obj = WriteCubeObj(test::ScratchDir("mesh_bounds"));
  MapLoadOptions o;
  o.inflation_radius_m = 0.0;
  o.fill_closed_meshes = true;
  const LoadedMap m = LoadMap(obj, o);
  // Aligned to 0.1 m around [0.25, 1.75], plus one voxel of border: [0.1, 1.9].
  EXPECT_NEAR(m.grid.spec().origin_m.x(), 0.1, 1e-9);
  EXPECT_EQ(m.grid.spec().dims.x(), 18);
  EXPECT_EQ(m.grid.CountOccupied(), 16 * 16 * 16);
}

TEST(MeshLoaderTest, BadMeshesGiveAClearError) {
  const std::string dir = test::ScratchDir("mesh_bad");
  const std::string obj = WriteCubeObj(dir);
  Assimp::Importer importer;
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(importer.ReadFile(obj, 0), "stlb", dir + "/cut.stl"), AI_SUCCESS);
  std::filesystem::resize_file(dir + "/cut.stl", 300);
  std::ofstream(dir + "/noise.ply")
      << "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n";
  std::ofstream(dir + "/empty.stl").close();
  std::ofstream(dir + "/points.obj") << "v 0 0 0\nv 1 0 0\n";
  for (const std::string name : {"cut.stl", "noise.ply", "empty.stl", "points.obj", "none.obj"}) {
    const std::string path = dir + "/" + name;
    try {
      ReadMeshTriangles(path, nullptr);
      ADD_FAILURE() << "expected an error for " << name;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace eva
