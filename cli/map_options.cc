#include "map_options.h"

#include <iostream>

#include "eva/common/error.h"

namespace eva::cli {

void MapArguments::Register(CLI::App* app, bool positional) {
  const char* help =
      "Map file: .pcd, .bt/.ot, a mesh (.obj .stl .ply .dae ...) or a scenario .yaml";
  if (positional) {
    app->add_option("map", path, help)->required();
  } else {
    app->add_option("--map", path, help);
  }
  resolution_option =
      app->add_option("--resolution", resolution_m,
                      "Voxel size in metres (default: the scenario's, the OctoMap tree's, or 0.1)");
  app->add_option("--inflate", inflation_radius_m, "Obstacle inflation radius in metres")
      ->capture_default_str();
  app->add_option("--bounds", bounds, "Grid bounds: xmin ymin zmin xmax ymax zmax (metres)")
      ->expected(6);
  app->add_flag("--fill", fill, "Meshes: fill the inside of closed surfaces");
  app->add_option("--max-memory-gb", max_memory_gb,
                  "Memory budget (GB): a dense grid of the map, or a sparse map's blocks and a "
                  "flight's window")
      ->capture_default_str();
}

void MapArguments::RegisterMargin(CLI::App* app) {
  app->add_option("--margin", margin_m,
                  "Without bounds, the grid holds the map's data and the start, goal, log or "
                  "route with this margin around them (m)")
      ->capture_default_str();
}

MapLoadOptions MapArguments::ToOptions() const {
  MapLoadOptions o;
  if (resolution_option != nullptr && resolution_option->count() > 0) o.resolution_m = resolution_m;
  o.inflation_radius_m = inflation_radius_m;
  if (bounds.size() == 6) {
    o.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(bounds[0], bounds[1], bounds[2]),
                                   Eigen::Vector3d(bounds[3], bounds[4], bounds[5]));
  }
  o.fill_closed_meshes = fill;
  o.memory_budget_bytes = max_memory_gb * 1e9;
  o.margin_m = margin_m;
  std::string error;
  if (!o.IsValid(&error)) throw Error(path + ": " + error);
  return o;
}

MapSource MapArguments::Source() const { return {path, ToOptions(), std::nullopt}; }

void PrintLoaded(const Map& map) {
  const MapLoadSummary s = map.summary();
  std::cerr << "eva: loaded " << s.path << " (" << s.format << ", " << map.spec().DimsString()
            << " voxels at " << map.spec().resolution_m << " m)\n";
}

Map LoadMapPrinting(const MapArguments& args) {
  Map map = Map::Load(args.path, args.ToOptions());
  PrintLoaded(map);
  return map;
}

}  // namespace eva::cli
