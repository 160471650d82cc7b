// Seeded generators of the benchmark worlds of the paper.
//
// Every world is a box of size_m, centred on the origin in x and y, with the
// ground at z = 0 and x along the long side. Obstacles are solids; the map is
// the set of points at the centres of the voxels of a lattice of spacing
// resolution_m (aligned with the scenario's bounds) that lie inside a solid,
// so that loading the map with the scenario's bounds and resolution gives back
// exactly those voxels. Same options and seed: the same points, in the same
// order, on every machine (std::mt19937 with our own mapping to [0, 1)).
//
//   forest: vertical pillars (full height), radii uniform in [min, max],
//           round(density * footprint area) of them, at least min_gap_m apart
//           and outside a clear zone around start and goal;
//   gate:   a wall across the corridor at x = 0 with one opening of
//           gate_width_m x gate_height_m (from the ground);
//   ring:   a thin torus in the plane x = 0 around the start-goal line;
//   gap:    a wall with a narrow full-height gap off the centre line, and a
//           block right behind the gap, so that the vehicle must turn after
//           passing it (the paper's indoor test);
//   room:   the box's walls, floor and ceiling (wall_thickness_m) and
//           nothing inside: an empty room to replan a logged flight in;
//   band:   a long flight: pillars as the forest's (density, radii, gaps,
//           clear zones, full height size_m.z()) in a band of band_width_m
//           around the straight route of route_length_m from the start
//           (default (0, 0, 1)) along route_heading_deg (from +x towards
//           +y), with a lane of lane_width_m kept clear along it (0: none).
//           Its bounds are the band's box, aligned to the resolution.
// Throws eva::Error for invalid options or a forest too dense to place.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "eva/map/occupancy_grid.h"
#include "eva/map/scenario.h"

namespace eva {

enum class MapKind { kForest, kGate, kRing, kGap, kRoom, kBand };

// Parses "forest", "gate", "ring", "gap", "room" or "band"; throws
// eva::Error otherwise.
MapKind ParseMapKind(const std::string& name);
std::string MapKindName(MapKind kind);

struct MapGeneratorOptions {
  Eigen::Vector3d size_m{40.0, 5.0, 3.0};  // x (length), y (width), z (height).
  double resolution_m = 0.1;               // Lattice spacing of the written points.
  uint32_t seed = 1;
  // Start and goal; unset (NaN) means 1 m inside each end, on the centre line,
  // 1 m above the ground: (-19, 0, 1) and (19, 0, 1) for the default size.
  Eigen::Vector3d start_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d goal_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());

  // forest
  double density_per_m2 = 0.16;  // Pillars per square metre of footprint.
  double min_radius_m = 0.15;
  double max_radius_m = 0.3;
  // Free space between any two pillars: 0.8 m leaves room for the default
  // planner (0.1 m inflation on each side plus 0.3 m A* clearance on each).
  double min_gap_m = 0.8;
  double clear_radius_m = 1.5;  // No pillar within this horizontal distance of start/goal.
  // gate
  double gate_width_m = 1.0;
  double gate_height_m = 2.0;
  double gate_offset_m = 0.0;  // y of the opening's centre.
  double wall_thickness_m = 0.2;
  // ring
  double ring_radius_m = 0.8;  // From the ring's centre to the tube's centre.
  double ring_tube_radius_m = 0.15;
  // gap
  double gap_width_m = 1.0;                // Passable with the default inflation and A* clearance.
  double gap_offset_m = 1.0;               // y of the gap's centre.
  double block_distance_m = 1.5;           // From the wall to the block's near face.
  Eigen::Vector2d block_size_m{1.0, 2.0};  // Along x and y.
  // band
  double route_length_m = 100.0;
  double route_heading_deg = 0.0;
  double band_width_m = 20.0;
  double lane_width_m = 0.0;

  bool IsValid(MapKind kind, std::string* error) const;
};

struct GeneratedMap {
  std::vector<Eigen::Vector3d> points;  // Obstacle voxel centres.
  Scenario scenario;                    // Bounds, resolution, start, goal, parameters.
  int obstacles = 0;                    // Pillars, walls, blocks or rings placed.
};

// `map_file_name` is written into the scenario's `map` field.
GeneratedMap GenerateMap(MapKind kind, const MapGeneratorOptions& options,
                         const std::string& map_file_name);

// The occupancy grid of a generated map at its scenario's bounds and
// resolution, inflated by `inflation_radius_m`: what loading the written files
// gives (LoadMap), without writing them.
OccupancyGrid GeneratedMapGrid(const GeneratedMap& map, double inflation_radius_m = 0.1);

}  // namespace eva
