// Map: a map as the use cases take it, knowing what it is: the occupancy as
// read (before inflation, the true map that flights collide with), the
// inflation radius the planner puts around obstacles (its configuration
// space for a vehicle of that radius), and, made on first use, the inflated
// occupancy and its ESDF: the field the planner plans in when it knows the
// whole map, and the one `eva map query` reports.
//
// Every use case given a Map behaves as given its file loaded with the same
// options (fly, replan, plan reference, plan local: the same flight, bit for
// bit), with one difference: a file loaded for a use case gets a grid that
// holds the use case's points (start, goal, log, route) with the margin
// around each, while a Map's grid is the one it was loaded with.
//
// A map is held dense (a grid of its box) or, with more than
// MapLoadOptions::max_dense_voxels voxels, sparse (blocks where obstacles
// are: flights on it go through a window, any length); the other form and
// the field are made on demand, a sparse map's dense forms only within the
// memory budget it was loaded with.
//
// A value type: copies share the same immutable contents; what is made on
// demand is made once, by whichever copy asks first (thread-safe).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eva/map/esdf.h"
#include "eva/map/map_loader.h"
#include "eva/map/occupancy_grid.h"
#include "eva/map/scenario.h"
#include "eva/map/sparse_occupancy.h"

namespace eva {

class Map {
 public:
  // Reads `path` (map_loader.h) with `options`. The grid is the map as read;
  // options.inflation_radius_m is the inflation the planner uses (and the
  // field is made with), not applied to the true map. Throws eva::Error.
  static Map Load(const std::string& path, const MapLoadOptions& options = {});

  // A map read already (a generated world, a grid of the caller's), not
  // inflated.
  Map(OccupancyGrid true_grid, double inflation_radius_m, MapLoadSummary summary = {},
      std::optional<Scenario> scenario = std::nullopt);
  // A sparse one; its dense forms are made within memory_budget_bytes.
  Map(SparseOccupancy true_map, double inflation_radius_m, double memory_budget_bytes,
      MapLoadSummary summary = {}, std::optional<Scenario> scenario = std::nullopt);

  bool is_sparse() const;
  // What a sparse map's dense forms and inflation may take (bytes; a dense
  // map's: unbounded).
  double memory_budget_bytes() const;
  const GridSpec& spec() const;
  // The true map, sparse (a dense map's made on first use).
  std::shared_ptr<const SparseOccupancy> true_sparse() const;
  // The true map's grid (a sparse map's made on first use; throws
  // eva::Error, naming its size and the budget, when it does not fit).
  const OccupancyGrid& true_grid() const;
  double inflation_radius_m() const;
  // What was read; its inflate_ms and load_ms cover the inflation once the
  // field has been made (field_summary()), and are otherwise read + voxelize.
  MapLoadSummary summary() const;
  const std::optional<Scenario>& scenario() const;

  // The true grid inflated by inflation_radius_m, and its ESDF (made on
  // first use; a sparse map's throw as true_grid()).
  const OccupancyGrid& inflated_grid() const;
  const Esdf& field() const;
  const EsdfSummary& field_summary() const;

 private:
  struct Contents;
  explicit Map(std::shared_ptr<Contents> contents);
  const Contents& Made() const;      // With the inflated grid and its field.
  const Contents& WithGrid() const;  // With the true grid.

  std::shared_ptr<Contents> contents_;
};

// Where a use case takes its map from: a file, loaded for it, or a Map
// loaded already.
struct MapSource {
  std::string path;        // Without `map`: the file to load.
  MapLoadOptions options;  // How to load `path` (inflation_radius_m: the planner's).
  std::optional<Map> map;

  // `map`, or `path` loaded with `contain_points` added to the points its
  // grid must hold (when it has no bounds: map_loader.h). Throws eva::Error
  // when neither is given or the file does not load.
  Map Resolve(const std::vector<Eigen::Vector3d>& contain_points = {}) const;
  // The inflation the planner uses: the Map's, or options.inflation_radius_m.
  double inflation_radius_m() const;
  // The scenario the map comes with: the Map's (read from a scenario
  // file), or `path`'s when it is a scenario file (read now); none for a
  // map file. Throws eva::Error for a scenario file that does not read.
  std::optional<Scenario> FindScenario() const;
};

// The index of the first of `points` outside the grid, if any, and a
// sentence for it: "(x, y, z) lies outside [x0, x1] x [y0, y1] x [z0, z1]"
// (the point, then the bounds).
struct OutsidePoint {
  size_t index = 0;
  std::string point, bounds;  // "(x, y, z)", "[x0, x1] x [y0, y1] x [z0, z1]".
  std::string sentence;
};
std::optional<OutsidePoint> FirstOutside(const std::vector<Eigen::Vector3d>& points,
                                         const GridSpec& spec);

}  // namespace eva
