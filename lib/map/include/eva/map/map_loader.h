// LoadMap: any supported map file to an inflated OccupancyGrid.
//
// Formats, chosen by extension:
//   .pcd                PCL point cloud (pcd_io.h)
//   .bt, .ot            OctoMap tree (octomap_loader.h)
//   .yaml, .yml         a Scenario (scenario.h): its map, bounds and resolution
//   anything assimp reads (.obj .stl .ply .dae ...): a mesh (mesh_loader.h)
// The pipeline: read obstacles -> grid spec (given bounds, else the
// scenario's, else aligned around the data and the points the grid must hold
// with their margin) -> check the memory budget -> rasterize (obstacles
// outside given bounds are dropped and counted) -> fill closed meshes
// (option) -> inflate. Space outside the data is free.
// Throws eva::Error naming the file for every bad input: unknown extension,
// unreadable file, no obstacle inside the bounds, invalid options, a grid over
// the memory budget (with the size it would need).
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

#include "eva/map/occupancy_grid.h"
#include "eva/map/scenario.h"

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
  // Maps whose grid would need more memory are refused up front.
  double memory_budget_bytes = 4e9;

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
  // Wall times: reading the file (and the scenario), voxelizing (the grid's
  // bounds, rasterizing, filling meshes), inflating; load_ms is their sum.
  double read_ms = 0.0, voxelize_ms = 0.0, inflate_ms = 0.0;
  double load_ms = 0.0;
};

struct LoadedMap {
  OccupancyGrid grid;
  MapLoadSummary summary;
  std::optional<Scenario> scenario;  // Set when a scenario file was loaded.
};

LoadedMap LoadMap(const std::string& path, const MapLoadOptions& options = {});

}  // namespace eva
