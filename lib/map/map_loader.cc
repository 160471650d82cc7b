#include "eva/map/map_loader.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "eva/common/error.h"
#include "eva/common/text_fields.h"
#include "eva/map/mesh_loader.h"
#include "eva/map/obstacle_geometry.h"
#include "eva/map/octomap_loader.h"
#include "eva/map/pcd_io.h"

namespace eva {
namespace {

constexpr double kDefaultResolutionM = 0.1;

std::string LowerExtension(const std::string& path) {
  return LowerCase(std::filesystem::path(path).extension().string());
}

}  // namespace

bool MapLoadOptions::IsValid(std::string* error) const {
  std::ostringstream msg;
  if (resolution_m && (!std::isfinite(*resolution_m) || *resolution_m <= 0.0)) {
    msg << "resolution must be a positive number of metres, got " << *resolution_m;
  } else if (!std::isfinite(inflation_radius_m) || inflation_radius_m < 0.0) {
    msg << "inflation radius must be zero or a positive number of metres, got "
        << inflation_radius_m;
  } else if (!std::isfinite(margin_m) || margin_m < 0.0) {
    msg << "margin must be zero or a positive number of metres, got " << margin_m;
  } else if (!std::all_of(contain_points.begin(), contain_points.end(),
                          [](const Eigen::Vector3d& p) { return p.allFinite(); })) {
    msg << "a point the grid must hold is not finite";
  } else if (!std::isfinite(memory_budget_bytes) || memory_budget_bytes <= 0.0) {
    msg << "memory budget must be positive, got " << memory_budget_bytes << " bytes";
  } else if (bounds && (!bounds->min().allFinite() || !bounds->max().allFinite() ||
                        !(bounds->max().array() > bounds->min().array()).all())) {
    msg << "bounds must be finite and have volume";
  } else {
    return true;
  }
  if (error != nullptr) *error = msg.str();
  return false;
}

LoadedMap LoadMap(const std::string& path, const MapLoadOptions& options_in) {
  std::string error;
  if (!options_in.IsValid(&error)) throw Error(path + ": " + error);
  const auto start = std::chrono::steady_clock::now();
  const std::string ext = LowerExtension(path);

  LoadedMap result;
  MapLoadOptions options = options_in;
  std::string map_path = path;
  result.summary.bounds_source = options.bounds ? "given" : "data";
  if (ext == ".yaml" || ext == ".yml") {
    result.scenario = ReadScenario(path);
    map_path = result.scenario->MapPath();
    if (!options.bounds && result.scenario->bounds) {
      options.bounds = result.scenario->bounds;
      result.summary.bounds_source = "scenario";
    }
    if (!options.resolution_m) options.resolution_m = result.scenario->resolution_m;
    const std::string inner = LowerExtension(map_path);
    if (inner == ".yaml" || inner == ".yml")
      throw Error(path + ": the map of a scenario cannot be a scenario");
  }

  const std::string map_ext = LowerExtension(map_path);
  MapLoadSummary& summary = result.summary;
  summary.path = map_path;
  ObstacleGeometry obstacles;
  if (map_ext == ".pcd") {
    PcdReadSummary pcd;
    obstacles.points = ReadPcdPoints(map_path, &pcd);
    summary.format = "pcd";
    summary.points = static_cast<int64_t>(obstacles.points.size());
    summary.skipped_points = pcd.skipped_points;
  } else if (map_ext == ".bt" || map_ext == ".ot") {
    OctomapReadSummary oct;
    obstacles.boxes = ReadOctomapOccupiedBoxes(map_path, &oct);
    summary.format = "octomap";
    summary.points = oct.occupied_leaves;
    summary.source_resolution_m = oct.resolution_m;
    if (!options.resolution_m) options.resolution_m = oct.resolution_m;
  } else if (IsMeshExtensionSupported(map_ext)) {
    MeshReadSummary mesh;
    obstacles.triangles = ReadMeshTriangles(map_path, &mesh);
    summary.format = "mesh";
    summary.points = mesh.triangles;
  } else {
    throw Error(map_path + ": unknown map format '" + map_ext +
                "' (expected .pcd, .bt, .ot, a scenario .yaml, or a mesh assimp reads: .obj, .stl, "
                ".ply, .dae, ...)");
  }
  if (obstacles.Empty()) throw Error(map_path + ": the map holds no obstacle");
  const auto read_end = std::chrono::steady_clock::now();

  const double res = options.resolution_m.value_or(kDefaultResolutionM);
  GridSpec spec;
  if (options.bounds) {
    spec = GridSpec::FromBounds(options.bounds->min(), options.bounds->max(), res);
  } else {
    Eigen::AlignedBox3d box = obstacles.Bounds();
    // Box obstacles end on their max face: keep that face out of a new voxel
    // (by more than AlignedAround's rounding tolerance of 1e-9 voxel).
    if (!obstacles.boxes.empty()) box.max() -= Eigen::Vector3d::Constant(1e-6 * res);
    if (summary.format == "mesh" && options.fill_closed_meshes) {
      box.min() -= Eigen::Vector3d::Constant(res);
      box.max() += Eigen::Vector3d::Constant(res);
    }
    for (const Eigen::Vector3d& p : options.contain_points) {
      box.extend(p - Eigen::Vector3d::Constant(options.margin_m));
      box.extend(p + Eigen::Vector3d::Constant(options.margin_m));
    }
    if (!options.contain_points.empty()) summary.bounds_source = "data+points";
    spec = GridSpec::AlignedAround(box.min(), box.max(), res);
  }
  spec.CheckMemoryBudget(options.memory_budget_bytes, map_path);

  result.grid = OccupancyGrid(spec);
  const RasterizeSummary raster = Rasterize(obstacles, &result.grid);
  summary.outside_bounds = raster.points_outside + raster.boxes_outside + raster.triangles_outside;
  if (summary.format == "mesh" && options.fill_closed_meshes) {
    summary.filled_voxels = result.grid.FillEnclosedSpace();
  }
  summary.occupied_before_inflation = result.grid.CountOccupied();
  if (summary.occupied_before_inflation == 0) {
    std::ostringstream msg;
    msg << map_path << ": no obstacle inside the bounds (" << summary.outside_bounds << " of "
        << summary.points << " outside)";
    throw Error(msg.str());
  }
  const auto voxelized = std::chrono::steady_clock::now();
  result.grid.Inflate(options.inflation_radius_m);
  const auto end = std::chrono::steady_clock::now();
  const auto ms = [](auto from, auto to) {
    return std::chrono::duration<double, std::milli>(to - from).count();
  };
  summary.read_ms = ms(start, read_end);
  summary.voxelize_ms = ms(read_end, voxelized);
  summary.inflate_ms = ms(voxelized, end);
  summary.load_ms = ms(start, end);
  return result;
}

}  // namespace eva
