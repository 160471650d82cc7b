#include "eva/map/map_loader.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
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

// Coordinates a map may hold (metres): beyond, doubles lose the voxel
// lattice's precision and a grid's indices their range.
constexpr double kMaxCoordinateM = 1e6;

// A map file's obstacles: a PCD's points, visited where they lie in the
// file (pcd_io.h), or the geometry of the other formats.
struct MapObstacles {
  std::optional<PcdPoints> pcd;
  ObstacleGeometry geometry;

  Eigen::AlignedBox3d Bounds() const {
    if (!pcd) return geometry.Bounds();
    Eigen::AlignedBox3d box;
    pcd->ForEach([&box](const Eigen::Vector3d& p) { box.extend(p); });
    return box;
  }
  RasterizeSummary Rasterize(const GridSpec& spec,
                             const std::function<void(const Eigen::Vector3i&)>& mark) const {
    if (!pcd) return eva::Rasterize(geometry, spec, mark);
    RasterizeSummary summary;
    pcd->ForEach([&](const Eigen::Vector3d& p) {
      if (!RasterizePoint(p, spec, mark)) ++summary.points_outside;
    });
    return summary;
  }
};

MapObstacles ReadObstacles(const std::string& map_path, const std::string& map_ext,
                           MapLoadSummary* summary) {
  MapObstacles obstacles;
  if (map_ext == ".pcd") {
    const PcdReadSummary& pcd = obstacles.pcd.emplace(map_path).summary();
    summary->format = "pcd";
    summary->points = pcd.points_in_file - pcd.skipped_points;
    summary->skipped_points = pcd.skipped_points;
  } else if (map_ext == ".bt" || map_ext == ".ot") {
    OctomapReadSummary oct;
    obstacles.geometry.boxes = ReadOctomapOccupiedBoxes(map_path, &oct);
    summary->format = "octomap";
    summary->points = oct.occupied_leaves;
    summary->source_resolution_m = oct.resolution_m;
  } else if (IsMeshExtensionSupported(map_ext)) {
    MeshReadSummary mesh;
    obstacles.geometry.triangles = ReadMeshTriangles(map_path, &mesh);
    summary->format = "mesh";
    summary->points = mesh.triangles;
  } else {
    throw Error(map_path + ": unknown map format '" + map_ext +
                "' (expected .pcd, .bt, .ot, a scenario .yaml, or a mesh assimp reads: .obj, .stl, "
                ".ply, .dae, ...)");
  }
  if (obstacles.pcd ? summary->points == 0 : obstacles.geometry.Empty()) {
    throw Error(map_path + ": the map holds no obstacle");
  }
  return obstacles;
}

void CheckCoordinates(const std::string& map_path, const Eigen::AlignedBox3d& box) {
  for (const Eigen::Vector3d& corner : {box.min(), box.max()}) {
    if (corner.cwiseAbs().maxCoeff() > kMaxCoordinateM) {
      std::ostringstream msg;
      msg.precision(10);
      msg << map_path << ": the map's obstacles reach (" << corner.x() << ", " << corner.y() << ", "
          << corner.z() << "), beyond +-1e6 m; eva maps in a local frame (subtract "
          << "the map's origin, as from UTM coordinates, before loading it)";
      throw Error(msg.str());
    }
  }
}

// The grid: the given bounds, or aligned around the data and the points it
// must hold.
GridSpec ChooseGrid(const MapObstacles& obstacles, const Eigen::AlignedBox3d& data_box,
                    const MapLoadOptions& options, MapLoadSummary* summary) {
  const double res = options.resolution_m.value_or(kDefaultResolutionM);
  if (options.bounds)
    return GridSpec::FromBounds(options.bounds->min(), options.bounds->max(), res);
  Eigen::AlignedBox3d box = data_box;
  // Box obstacles end on their max face: keep that face out of a new voxel
  // (by more than AlignedAround's rounding tolerance of 1e-9 voxel).
  if (!obstacles.geometry.boxes.empty()) box.max() -= Eigen::Vector3d::Constant(1e-6 * res);
  if (summary->format == "mesh" && options.fill_closed_meshes) {
    box.min() -= Eigen::Vector3d::Constant(res);
    box.max() += Eigen::Vector3d::Constant(res);
  }
  for (const Eigen::Vector3d& p : options.contain_points) {
    box.extend(p - Eigen::Vector3d::Constant(options.margin_m));
    box.extend(p + Eigen::Vector3d::Constant(options.margin_m));
  }
  if (!options.contain_points.empty()) summary->bounds_source = "data+points";
  return GridSpec::AlignedAround(box.min(), box.max(), res);
}

// A sparse map's memory budget, checked as its blocks are allocated.
struct BlockBudget {
  const std::string& map_path;
  double budget_bytes;

  // The most blocks within the budget.
  int64_t MaxBlocks() const {
    return static_cast<int64_t>(budget_bytes / SparseOccupancy::BlockBytes(1));
  }
  void Check(int64_t blocks) const {
    if (blocks <= MaxBlocks()) return;
    throw Error(map_path + ": the map needs at least " + BlocksOverBudget(blocks, budget_bytes));
  }
  void Inflate(SparseOccupancy* map, double radius_m) const {
    if (map->Inflate(radius_m, MaxBlocks())) return;
    std::ostringstream msg;
    msg << map_path << ": its inflation by " << radius_m << " m could need more than "
        << BlocksOverBudget(MaxBlocks(), budget_bytes);
    throw Error(msg.str());
  }
};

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
  } else if (max_dense_voxels < 0) {
    msg << "max_dense_voxels must be zero or positive, got " << max_dense_voxels;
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
  std::error_code ec;
  summary.file_bytes = static_cast<double>(std::filesystem::file_size(map_path, ec));
  if (ec) summary.file_bytes = 0;
  MapObstacles obstacles = ReadObstacles(map_path, map_ext, &summary);
  if (summary.format == "octomap" && !options.resolution_m) {
    options.resolution_m = summary.source_resolution_m;
  }
  const Eigen::AlignedBox3d data_box = obstacles.Bounds();
  CheckCoordinates(map_path, data_box);
  const auto read_end = std::chrono::steady_clock::now();

  const GridSpec spec = ChooseGrid(obstacles, data_box, options, &summary);
  const bool fill = summary.format == "mesh" && options.fill_closed_meshes;
  RasterizeSummary raster;
  if (spec.NumVoxels() > options.max_dense_voxels && !fill) {
    summary.storage = "sparse";
    SparseOccupancy& map = result.sparse.emplace(spec);
    const BlockBudget budget{map_path, options.memory_budget_bytes};
    raster = obstacles.Rasterize(spec, [&](const Eigen::Vector3i& v) {
      map.Set(v);
      budget.Check(map.blocks());
    });
    summary.occupied_before_inflation = map.CountOccupied();
  } else {
    summary.storage = "dense";
    spec.CheckMemoryBudget(options.memory_budget_bytes, map_path);
    result.grid = OccupancyGrid(spec);
    raster =
        obstacles.Rasterize(spec, [&](const Eigen::Vector3i& v) { result.grid.SetOccupied(v); });
    if (fill) summary.filled_voxels = result.grid.FillEnclosedSpace();
    summary.occupied_before_inflation = result.grid.CountOccupied();
  }
  summary.outside_bounds = raster.points_outside + raster.boxes_outside + raster.triangles_outside;
  if (summary.occupied_before_inflation == 0) {
    std::ostringstream msg;
    msg << map_path << ": no obstacle inside the bounds (" << summary.outside_bounds << " of "
        << summary.points << " outside)";
    throw Error(msg.str());
  }
  const auto voxelized = std::chrono::steady_clock::now();
  if (result.sparse) {
    BlockBudget{map_path, options.memory_budget_bytes}.Inflate(&*result.sparse,
                                                               options.inflation_radius_m);
    summary.blocks = result.sparse->blocks();
    summary.map_bytes = result.sparse->bytes();
  } else {
    result.grid.Inflate(options.inflation_radius_m);
    summary.map_bytes = static_cast<double>(spec.NumVoxels());
  }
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

double MapLoadSummary::ReadMegabytesPerSecond() const {
  const double s = (read_ms + voxelize_ms) / 1000.0;
  return s > 0.0 ? file_bytes / 1e6 / s : 0.0;
}

}  // namespace eva
