// LoadMap: any supported map file to an inflated OccupancyGrid.
//
// Formats, chosen by extension:
//   .pcd                PCL point cloud (pcd_io.h)
//   .bt, .ot            OctoMap tree (octomap_loader.h)
//   .yaml, .yml         a Scenario (scenario.h): its map, bounds and resolution
//   anything assimp reads (.obj .stl .ply .dae ...): a mesh (mesh_loader.h)
// The pipeline: read obstacles (a binary PCD is read in place, streamed
// twice, never held) -> grid spec (given bounds, else the scenario's, else
// aligned around the data and the points the grid must hold with their
// margin) -> rasterize (obstacles outside given bounds are dropped and
// counted) into a dense grid, or into a sparse map (sparse_occupancy.h) when
// the grid would have more than max_dense_voxels voxels -> fill closed
// meshes (option, dense only) -> inflate. Space outside the data is free.
// Throws eva::Error naming the file for every bad input: unknown extension,
// unreadable file, no obstacle inside the bounds, invalid options,
// coordinates beyond +-1e6 m, a dense grid over the memory budget (with the
// size it would need), a sparse map whose blocks pass it (with the number of
// blocks, as soon as they do).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "eva/map/occupancy_grid.h"
#include "eva/map/scenario.h"
#include "eva/map/sparse_occupancy.h"

namespace eva {

struct MapLoadOptions {
  // Voxel size. Unset: the scenario's, else the OctoMap tree's, else 0.1 m.
  std::optional<double> resolution_m;
  // Grid bounds. Unset: the scenario's, else aligned around the data and
  // contain_points.
  std::optional<Eigen::AlignedBox3d> bounds;
  // Without bounds, the grid also holds these points (a start and a goal, a
  // logged flight, a route) and margin_m around each (metres): take-off
  // pads, goals and the first metres of a log often lie outside the mapped
  // obstacles. Ignored when bounds are given or come from a scenario.
  std::vector<Eigen::Vector3d> contain_points;
  double margin_m = 1.0;
  // Obstacles are dilated by this radius (metres, exact Euclidean).
  double inflation_radius_m = 0.1;
  // Meshes: mark the inside of closed surfaces as occupied (solids), not only
  // the voxels the surface touches. Bounds from the data get one voxel of
  // free border so that the outside is reachable.
  bool fill_closed_meshes = false;
  // Maps whose grid would need more memory are refused up front; sparse
  // maps as soon as their blocks need more.
  double memory_budget_bytes = 4e9;
  // A map whose grid has more voxels is held sparse: its blocks cost its
  // obstacles, not its box (FlightOptions::max_dense_voxels has the same
  // default: such maps are flown through a window). fill_closed_meshes keeps
  // a map dense.
  int64_t max_dense_voxels = 8'000'000;

  // Returns false and a message naming the field when an option is invalid.
  bool IsValid(std::string* error) const;
};

struct MapLoadSummary {
  std::string path;            // The map file read (for a scenario, its map).
  std::string format;          // "pcd", "octomap", "mesh".
  int64_t points = 0;          // Obstacle primitives read: points, leaves or triangles.
  int64_t skipped_points = 0;  // Non-finite points skipped (PCD).
  int64_t outside_bounds = 0;  // Primitives dropped because they lie outside the bounds.
  int64_t occupied_before_inflation = 0;
  int64_t filled_voxels = 0;         // Marked by fill_closed_meshes.
  double source_resolution_m = 0.0;  // OctoMap: the tree's resolution.
  // What set the grid's bounds: "given" (the bounds option), "scenario",
  // "data" (around the map's data), "data+points" (the data and
  // contain_points with their margin).
  std::string bounds_source;
  // "dense" (a grid of the bounds, one byte a voxel) or "sparse" (blocks).
  std::string storage;
  int64_t blocks = 0;     // Sparse: blocks of 16^3 voxels allocated.
  double map_bytes = 0;   // The occupancy's memory as held (bytes).
  double file_bytes = 0;  // The map file's size (bytes).
  // Wall times: reading the file (and the scenario, and for a streamed PCD
  // its bounds pass), voxelizing (the grid's bounds, rasterizing, filling
  // meshes), inflating; load_ms is their sum.
  double read_ms = 0.0, voxelize_ms = 0.0, inflate_ms = 0.0;
  double load_ms = 0.0;
  // The file's bytes over read_ms + voxelize_ms (MB/s, 1 MB = 1e6 bytes).
  double ReadMegabytesPerSecond() const;
};

struct LoadedMap {
  OccupancyGrid grid;                     // A dense map's (storage "dense").
  std::optional<SparseOccupancy> sparse;  // Or a sparse map's.
  MapLoadSummary summary;
  std::optional<Scenario> scenario;  // Set when a scenario file was loaded.

  const GridSpec& spec() const { return sparse ? sparse->spec() : grid.spec(); }
};

LoadedMap LoadMap(const std::string& path, const MapLoadOptions& options = {});

}  // namespace eva
