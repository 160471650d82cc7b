#include "map_options.h"

#include <cstdio>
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
  app->add_option("--max-memory-gb", max_memory_gb, "Refuse grids needing more memory (GB)")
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

nlohmann::json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::optional<OutsidePoint> FirstOutside(const std::vector<Eigen::Vector3d>& points,
                                         const GridSpec& spec) {
  for (size_t i = 0; i < points.size(); ++i) {
    if (spec.Contains(points[i])) continue;
    const Eigen::Vector3d& p = points[i];
    const Eigen::Vector3d lo = spec.origin_m, hi = spec.MaxCorner();
    char sentence[240];
    std::snprintf(sentence, sizeof(sentence),
                  "(%.2f, %.2f, %.2f) lies outside [%.2f, %.2f] x [%.2f, %.2f] x [%.2f, %.2f]",
                  p.x(), p.y(), p.z(), lo.x(), hi.x(), lo.y(), hi.y(), lo.z(), hi.z());
    return OutsidePoint{i, sentence};
  }
  return std::nullopt;
}

nlohmann::json MapBoundsJson(const LoadedMap& map) {
  return {{"min", Vec3Json(map.grid.spec().origin_m)},
          {"max", Vec3Json(map.grid.spec().MaxCorner())},
          {"source", map.summary.bounds_source}};
}

MapWithField LoadMapWithField(const MapArguments& args,
                              const std::vector<Eigen::Vector3d>& contain_points) {
  MapWithField m;
  MapLoadOptions options = args.ToOptions();
  options.contain_points = contain_points;
  m.map = LoadMap(args.path, options);
  std::cerr << "eva: loaded " << m.map.summary.path << " (" << m.map.summary.format << ", "
            << m.map.grid.spec().DimsString() << " voxels at " << m.map.grid.spec().resolution_m
            << " m)\n";
  m.esdf = Esdf::Compute(m.map.grid, &m.esdf_summary);
  return m;
}

}  // namespace eva::cli
